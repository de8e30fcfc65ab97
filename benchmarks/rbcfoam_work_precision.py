"""rbcFoam speed against accuracy on the straight-capillary parachute (cases/parachute.yaml).

Measured in one run, on the same machine:
  * the cost of one rbcFoam outer iteration against one stock simpleFoam iteration on the same mesh
    (ratio), outer iterations per step, wall time per simulated millisecond at each fixed step;
  * L/D and cell velocity at the end time for each mesh level and time step, and their difference
    from the finest level (a work–precision table).

    .venv/bin/python benchmarks/rbcfoam_work_precision.py [--end 5e-3] [--sizes 0.7 0.5 0.35]
                                                         [--dts 4e-4 2e-4 1e-4]

The finest mesh is run at the smallest step; the other mesh levels at the smallest step too (mesh
error), and the finest mesh at each larger step (time error).
"""

from __future__ import annotations

import argparse
import re
import tempfile
import time
from pathlib import Path

from foamrbc.case import make_case
from foamrbc.foam import build, run_program
from foamrbc.foam.build import built_env
from foamrbc.scene import load_scene, resolve
from foamrbc.case.rbc_case import RbcCase


def parachute_case(root: Path, size_um: float, dt: float, end: float) -> Path:
    raw = load_scene("parachute")
    base_dir = raw.pop("_base_dir", None)
    raw["mesh"]["size_um"] = size_um
    raw["time"].update({"end_s": end, "dt_s": dt, "max_dt_s": dt, "adaptive": False, "write_interval_s": end})
    case = root / f"size{size_um:g}-dt{dt:g}"
    make_case(resolve(raw, base_dir=base_dir), case, progress=lambda *_: None)
    return case


def n_cells(case: Path) -> int:
    owner = (case / "constant" / "polyMesh" / "owner").read_text()
    return int(re.search(r"nCells:\s*(\d+)", owner).group(1))


def run_rbcfoam(case: Path) -> dict:
    started = time.perf_counter()
    run_program("rbcFoam", case, env=built_env(), check=False)
    wall = time.perf_counter() - started
    status = (case / "postProcessing" / "rbcFoam" / "status").read_text()
    rows = RbcCase(case).steps()
    outer = sum(int(float(r["outer_iterations"])) for r in rows)
    last = rows[-1]
    return {"wall": wall, "steps": len(rows), "outer": outer, "time": float(last["time_s"]),
            "ld": float(last["aspect_ratio_0"]), "velocity": float(last["velocity_x_m_s_0"]),
            "state": re.search(r"state\s+(\w+);", status).group(1)}


def simplefoam_iteration_cost(case: Path, iterations: int = 100) -> float:
    """Wall time of one simpleFoam iteration on the case's mesh (whole domain as plasma)."""
    control = case / "system" / "controlDict"
    text = control.read_text()
    text = re.sub(r"application\s+\w+;", "application simpleFoam;", text)
    text = re.sub(r"endTime\s+[^;]+;", f"endTime {iterations};", text)
    text = re.sub(r"deltaT\s+[^;]+;", "deltaT 1;", text)
    text = re.sub(r"writeInterval\s+[^;]+;", f"writeInterval {iterations};", text)
    text = re.sub(r"adjustTimeStep\s+\w+;", "adjustTimeStep no;", text)
    control.write_text(text)
    p = case / "0" / "p"
    p.write_text(p.read_text().replace("[1 -1 -2 0 0 0 0]", "[0 2 -2 0 0 0 0]"))
    fv = case / "system" / "fvSolution"
    fv.write_text(re.sub(r"residualControl\s*\{[^}]*\}", "residualControl { p 1e-30; U 1e-30; }", fv.read_text()))
    started = time.perf_counter()
    run_program("simpleFoam", case, env=built_env())
    return (time.perf_counter() - started) / iterations


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--end", type=float, default=5e-3, help="simulated time of each run [s]")
    ap.add_argument("--sizes", type=float, nargs="+", default=[0.7, 0.5, 0.35], help="mesh sizes [um], coarse first")
    ap.add_argument("--dts", type=float, nargs="+", default=[4e-4, 2e-4, 1e-4], help="time steps [s], large first")
    args = ap.parse_args()
    build(progress=lambda *_: None)
    root = Path(tempfile.mkdtemp(prefix="rbcfoam-wp-"))
    finest, smallest = min(args.sizes), min(args.dts)
    runs = [(s, smallest) for s in sorted(args.sizes, reverse=True)]
    runs += [(finest, dt) for dt in sorted(args.dts, reverse=True) if dt != smallest]
    results = {}
    for size, dt in runs:
        case = parachute_case(root, size, dt, args.end)
        results[(size, dt)] = {"cells": n_cells(case), **run_rbcfoam(case)}
        r = results[(size, dt)]
        print(f"  ran size {size:g} um, dt {dt:g} s: {r['cells']} cells, {r['steps']} steps, "
              f"{r['wall']:.1f} s, {r['state']}", flush=True)
    cost = {}
    for size in args.sizes:
        case = parachute_case(root / "simple", size, smallest, args.end)
        cost[size] = simplefoam_iteration_cost(case)

    ref = results[(finest, smallest)]
    print(f"\nparachute, {args.end * 1e3:g} ms simulated; reference: size {finest:g} um, dt {smallest:g} s "
          f"(L/D {ref['ld']:.5f}, U_cell {ref['velocity'] * 1e3:.5f} mm/s); cases in {root}")
    print(f"{'size um':>8} {'cells':>6} {'dt s':>8} {'steps':>5} {'outer/step':>10} {'wall s':>7} "
          f"{'s per ms':>8} {'outer/simpleFoam it':>19} {'L/D':>8} {'L/D err':>9} {'U err':>9} state")
    for (size, dt), r in results.items():
        per_outer = r["wall"] / max(r["outer"], 1)
        print(f"{size:8g} {r['cells']:6d} {dt:8.0e} {r['steps']:5d} {r['outer'] / r['steps']:10.1f} "
              f"{r['wall']:7.1f} {r['wall'] / (r['time'] * 1e3):8.2f} {per_outer / cost[size]:19.1f} "
              f"{r['ld']:8.5f} {r['ld'] / ref['ld'] - 1:9.2e} {r['velocity'] / ref['velocity'] - 1:9.2e} "
              f"{r['state']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
