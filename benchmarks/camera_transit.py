"""A camera-frame transit along a capillary, and its shape and speed section by section.

Runs (or, with --summary-only, reads) a transit of a built-in scene (default ``capillary-1``: the
seed's cell from -650 um through the in-vivo-like capillary) with `foamrbc run`, which remeshes and
resumes, and prints from its ``steps.csv``:
  * steps, remeshes, rbcFoam wall time and wall time per 100 um of travel;
  * the volume record: |V/V0 - 1| (held by the dilation) and the corrections it took, largest per
    step and net over the run (the honest measure of what the point motion gains or loses);
  * for the middle cell (of 1, 3 or 5): L/D, the cell velocity and its ratio to the mean plasma
    velocity Q/(pi R(x)^2), and what the cells add to the window's resistance dp/Q over the
    plasma-only Poiseuille resistance, in the straight part upstream, at each local minimum and
    maximum of R(x) (within 5 um of it, or a plateau's inner part) and in the straight part after.

    .venv/bin/python benchmarks/camera_transit.py CASE [--scene capillary-1] [--size 0.7]
                                                  [--max-dt 2e-3] [--summary-only]

A killed run resumes: run the same command again.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from foamrbc.scene import layout
from foamrbc.case import make_case
from foamrbc.cli import main as cli
from foamrbc.post.derived import mean_plasma_velocity, poiseuille_resistance, window_ends
from foamrbc.post.summary import sections  # the study table's sections too
from foamrbc.case.steps import solver_wall_time
from foamrbc.scene import load_scene, resolve
from foamrbc.case.rbc_case import RbcCase

UM = 1e-6


def transit_case(case: Path, scene_name: str, size_um: float, max_dt: float) -> dict:
    """The case's scene: the one it was made with, or the built-in one at this mesh size and step."""
    if (case / "scene.yaml").is_file():
        return load_scene(case / "scene.yaml")
    raw = load_scene(scene_name)
    base_dir = raw.pop("_base_dir", None)
    raw["mesh"] = {**raw.get("mesh", {}), "size_um": size_um}
    raw["time"].update({"max_dt_s": max_dt, "write_interval_s": 0.02})
    scene = resolve(raw, base_dir=base_dir)
    make_case(scene, case, progress=lambda *_: None)
    return scene


def summary(case: Path, scene: dict) -> None:
    rows = RbcCase(case).steps()
    col = lambda name: np.array([float(r[name]) for r in rows])  # noqa: E731
    n_cells = scene["cells"]["count"]
    mid = n_cells // 2  # the middle cell, as the seed reports for trains
    x, ld, u = col(f"centroid_x_m_{mid}") / UM, col(f"aspect_ratio_{mid}"), col(f"velocity_x_m_s_{mid}")
    volumes = [col(f"volume_m3_{k}") for k in range(n_cells)]
    corrections = [col(f"volume_correction_{k}") for k in range(n_cells)]
    profile = layout.capillary_profile(scene)
    # what the cells add to the window's resistance: (p_in - p_out)/Q less the plasma-only
    # Poiseuille resistance of the same window (for 0 cells the excess is 0 by definition)
    recorded = {name: col(name) for name in ("camera_shift_m", "window_length_m") if name in rows[0]}
    inlet, outlet = window_ends(scene, recorded if recorded else {"camera_shift_m": np.zeros(len(rows))})
    excess = col("resistance_Pa_s_m3") - poiseuille_resistance(scene, inlet, outlet)
    u_mean = mean_plasma_velocity(scene, col("flow_rate_m3_s"), x * UM)
    wall = solver_wall_time(rows)
    remeshes = RbcCase(case).remesh_count()
    print(f"{case}: {len(rows)} steps to t = {rows[-1]['time_s']} s, x {x[0]:.1f} -> {x[-1]:.1f} um, "
          f"{remeshes} remeshes, rbcFoam wall {wall:.0f} s ({wall / ((x[-1] - x[0]) / 100):.0f} s per 100 um)")
    for k, (volume, correction) in enumerate(zip(volumes, corrections)):
        print(f"cell {k} volume: max |V/V0 - 1| {np.abs(volume / volume[0] - 1).max():.1e}; correction largest "
              f"per step {np.abs(correction).max():.1e}, net {np.prod(1 + correction) - 1:+.2e}")
    if n_cells > 1:
        print(f"sections by cell {mid} (the middle one):")
    cap = scene["capillary"]
    # the shape settles over the first ~50 um (the parachute forms in ~0.1 s)
    for label, lo, hi in sections(profile, cap["start_um"], cap["end_um"], settled_um=x[0] + 50):
        k = (x >= lo) & (x <= hi)
        if k.any():
            print(f"  {label:28s} L/D {ld[k].mean():.4f} [{ld[k].min():.4f}, {ld[k].max():.4f}]  U_cell "
                  f"{u[k].mean() * 1e3:.3f} mm/s = {(u[k] / u_mean[k]).mean():.3f} U_mean  excess dp/Q "
                  f"{excess[k].mean():.3e} Pa s/m3  ({k.sum()} steps)")
        else:
            print(f"  {label:28s} not reached")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", type=Path, help="case directory (made if missing; resumed if there)")
    ap.add_argument("--scene", default="capillary-1", help="built-in camera-frame scene")
    ap.add_argument("--size", type=float, default=0.7, help="mesh size [um]")
    ap.add_argument("--max-dt", type=float, default=2e-3, help="largest time step [s]")
    ap.add_argument("--summary-only", action="store_true", help="only read the case's steps.csv")
    args = ap.parse_args()
    scene = transit_case(args.case, args.scene, args.size, args.max_dt)
    if not args.summary_only:
        cli(["run", str(args.case)])
    summary(args.case, scene)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
