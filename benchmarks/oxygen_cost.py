"""What oxygen costs: the species solve against the flow, and kinetic against equilibrium chemistry.

Measured in one run, on the same machine: the same short stretch of an oxygen scene (default
``oxygen-6.5``: five seed cells, placed at ``--at`` upstream of the throat, where they fit at
rest, with the permeable stretch moved to start 100 um before them, so O2 enters and hemoglobin
reacts from the first step) with the same steps (adaptive: the species do not feed back on the flow, so both
runs take the same step sequence), solved with ``chemistry: kinetic`` and with
``chemistry: equilibrium``. rbcFoam times its species solve and its reactions each step
(``species_wall_time_s``, ``reaction_wall_time_s`` in steps.csv), so each run also splits its own
wall time into flow (Stokes, membrane, mesh motion) and species; the flow part is the same physics
in both runs (the species do not feed back on the flow).

    .venv/bin/python benchmarks/oxygen_cost.py [--scene oxygen-6.5] [--size 0.7] [--end 0.02]
                                               [--at 420] [--keep DIR]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import tempfile
from pathlib import Path

import numpy as np

from foamrbc.case import make_case
from foamrbc.cli import main as cli
from foamrbc.foam import build
from foamrbc.scene import load_scene, resolve
from foamrbc.case.rbc_case import RbcCase


def oxygen_case(root: Path, scene_name: str, chemistry: str, size_um: float, end_s: float, at_um: float) -> Path:
    raw = load_scene(scene_name)
    base_dir = raw.pop("_base_dir", None)
    raw["physics"]["chemistry"] = chemistry
    raw["cells"]["mean_position_um"] = at_um
    raw["oxygen"]["permeable_start_um"] = at_um - 100
    raw.setdefault("mesh", {})["size_um"] = size_um
    raw["time"].update({"end_s": end_s, "write_interval_s": end_s})
    case = root / chemistry
    make_case(resolve(raw, base_dir=base_dir), case, progress=lambda *_: None)
    return case


def step_costs(case: Path) -> dict[str, np.ndarray]:
    rows = RbcCase(case).steps()
    col = lambda name: np.array([float(r[name]) for r in rows])  # noqa: E731
    wall = col("wall_time_s")
    # wall_time_s is the clock since this rbcFoam start (it restarts at each remesh): a step's cost
    # is the difference to the step before; the first step after each start includes the start-up
    # and is left out
    timed = np.flatnonzero(np.diff(wall) > 0) + 1
    mid = next(k for k in (2, 0) if f"so2_{k}" in rows[0])  # the middle of five cells, or the only one
    return {"step": wall[timed] - wall[timed - 1], "species": col("species_wall_time_s")[timed],
            "reaction": col("reaction_wall_time_s")[timed], "so2": col(f"so2_{mid}"), "rows": len(rows)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="oxygen-6.5")
    ap.add_argument("--size", type=float, default=0.7, help="mesh size [um]")
    ap.add_argument("--end", type=float, default=0.02, help="simulated time [s]")
    ap.add_argument("--at", type=float, default=420.0, help="cells' mean position [um]")
    ap.add_argument("--keep", type=Path, help="keep the cases in this directory")
    args = ap.parse_args()
    build(progress=lambda *_: None)
    with contextlib.ExitStack() as stack:
        root = args.keep or Path(stack.enter_context(tempfile.TemporaryDirectory(prefix="oxygen-cost-")))
        costs = {}
        for chemistry in ("kinetic", "equilibrium"):
            case = oxygen_case(root, args.scene, chemistry, args.size, args.end, args.at)
            with contextlib.redirect_stdout(io.StringIO()):
                if cli(["run", str(case)]) != 0:
                    raise SystemExit(f"{case}: run failed; see its log.rbcFoam")
            costs[chemistry] = step_costs(case)
    steps = {c["rows"] for c in costs.values()}
    print(f"{args.scene}, {args.size} um mesh, cells at {args.at} um, {args.end} s in {'/'.join(map(str, steps))} "
          f"steps (per step, mean over all but the first after each rbcFoam start):")
    for chemistry, c in costs.items():
        flow = c["step"] - c["species"]
        print(f"  {chemistry:11s} step {c['step'].mean():7.3f} s = flow {flow.mean():7.3f} s + species "
              f"{c['species'].mean():7.3f} s (of which reactions {c['reaction'].mean():7.3f} s); "
              f"species / flow {c['species'].mean() / flow.mean():.3f}; middle cell SO2 "
              f"{c['so2'][0]:.4f} -> {c['so2'][-1]:.4f}")
    kin, eq = costs["kinetic"], costs["equilibrium"]
    print(f"  kinetic / equilibrium: species {kin['species'].mean() / eq['species'].mean():.2f}, "
          f"reactions {kin['reaction'].mean() / eq['reaction'].mean():.2f}, "
          f"whole step {kin['step'].mean() / eq['step'].mean():.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
