"""What the camera saves: the camera window against the full-length mesh for the same cell.

Measured in one run, on the same machine, for one scene (default ``capillary-1``, the seed's cell at
-650 um in the in-vivo-like capillary):
  * cells of the camera mesh (a window around the cell that travels with it) and of the seed's
    standard ALE mesh of the whole capillary, and their ratio;
  * wall time per step (rbcFoam's own; `foamrbc run` remeshes both when the start-up deformation
    folds a cell) and outer iterations per step of each, over the same fixed steps from the same
    start (so the same physics is solved), and their ratio;
  * wall time per 100 um of travel: of that short camera run and, with ``--transit CASE``, of a
    camera transit already run (its whole ``steps.csv``, restarts and remeshes included).

    .venv/bin/python benchmarks/camera_cost.py [--scene capillary-1] [--size 0.7] [--steps 20]
                                               [--dt 5e-4] [--transit runs/capillary-1]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import re
import tempfile
from pathlib import Path

from foamrbc.case import make_case
from foamrbc.cli import main as cli
from foamrbc.foam import build
from foamrbc.case.steps import solver_wall_time
from foamrbc.scene import load_scene, resolve
from foamrbc.case.rbc_case import RbcCase

UM = 1e-6


def fixed_step_case(root: Path, scene_name: str, frame: str, size_um: float, steps: int, dt: float) -> Path:
    raw = load_scene(scene_name)
    base_dir = raw.pop("_base_dir", None)
    raw["physics"]["frame"] = frame
    raw.setdefault("mesh", {})["size_um"] = size_um
    raw["time"].update({"end_s": steps * dt, "dt_s": dt, "max_dt_s": dt, "adaptive": False,
                        "write_interval_s": steps * dt})
    case = root / frame
    make_case(resolve(raw, base_dir=base_dir), case, progress=lambda *_: None)
    return case


def steps_of(case: Path) -> list[dict]:
    return RbcCase(case).steps()


def n_cells(case: Path) -> int:
    owner = (case / "constant" / "polyMesh" / "owner").read_text()
    return int(re.search(r"nCells:\s*(\d+)", owner).group(1))


def travel_rate(rows: list[dict]) -> tuple[float, float]:
    """(distance travelled [m], rbcFoam wall time [s]) of a steps.csv."""
    position = "camera_position_m" if "camera_position_m" in rows[0] else "centroid_x_m_0"
    return float(rows[-1][position]) - float(rows[0][position]), solver_wall_time(rows)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="capillary-1", help="built-in scene with a camera frame")
    ap.add_argument("--size", type=float, default=0.7, help="mesh size [um] of both meshes")
    ap.add_argument("--steps", type=int, default=20, help="fixed steps of each run")
    ap.add_argument("--dt", type=float, default=5e-4, help="fixed time step [s]")
    ap.add_argument("--transit", type=Path, help="a camera transit case already run: its wall time per 100 um")
    args = ap.parse_args()
    build(progress=lambda *_: None)

    measured = {}
    with tempfile.TemporaryDirectory() as tmp:
        for frame in ("camera", "ale"):
            case = fixed_step_case(Path(tmp), args.scene, frame, args.size, args.steps, args.dt)
            cells = n_cells(case)
            # through `foamrbc run`, which remeshes when the start-up deformation folds the mesh;
            # the wall time is rbcFoam's own, step by step (remeshing not included)
            with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
                cli(["run", str(case)])
            rows = steps_of(case)
            measured[frame] = {
                "cells": cells, "steps": len(rows), "wall": travel_rate(rows)[1],
                "remeshes": RbcCase(case).remesh_count(),
                "outer": sum(int(float(r["outer_iterations"])) for r in rows) / len(rows),
                "ld": float(rows[-1]["aspect_ratio_0"]), "travel": travel_rate(rows)[0],
            }
    cam, ale = measured["camera"], measured["ale"]
    print(f"{args.scene}, {args.size:g} um mesh, {args.steps} fixed steps of {args.dt:g} s from the same start")
    print("mesh    cells  steps  remeshes  s/step  outer/step  L/D end   travel um")
    for frame, m in measured.items():
        print(f"{frame:6} {m['cells']:6d} {m['steps']:6d} {m['remeshes']:9d} {m['wall'] / m['steps']:7.2f}"
              f" {m['outer']:10.1f}  {m['ld']:.4f}  {m['travel'] / UM:9.2f}")
    print(f"full-length / camera: cells x{ale['cells'] / cam['cells']:.1f}, wall per step "
          f"x{(ale['wall'] / ale['steps']) / (cam['wall'] / cam['steps']):.1f}")
    print(f"camera, this run: {cam['wall'] / (cam['travel'] / UM) * 100:.0f} s of wall time per 100 um "
          "(start-up included: the cell is still deforming)")
    if args.transit:
        distance, wall = travel_rate(steps_of(args.transit))
        print(f"camera transit {args.transit}: {distance / UM:.1f} um in {wall:.0f} s of rbcFoam wall time, "
              f"{wall / (distance / UM) * 100:.0f} s per 100 um")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
