"""The straight-capillary parachute (cases/parachute.yaml) on two mesh levels and two time steps.

Runs `foamrbc run` (adaptive steps up to max_dt, remeshing when the moving mesh degrades) to the
end time and prints, for each run, the final L/D, cell velocity / mean plasma velocity, Δp/Q
against the plasma-only Poiseuille value of the section, remeshes, steps, wall time, and the
differences between levels — the convergence the rbcFoam issue asks the note to state.

    .venv/bin/python benchmarks/rbcfoam_parachute_convergence.py [--end 0.06] [--sizes 0.7 0.5]
                                                                [--max-dts 2e-3 1e-3] [--at T]
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path

from foamrbc.scene import layout
from foamrbc.case import make_case
from foamrbc.cli import main as foamrbc
from foamrbc.scene import load_scene, resolve
from foamrbc.case.rbc_case import RbcCase


def run(root: Path, size: float, max_dt: float, end: float, at: float) -> dict:
    raw = load_scene("parachute")
    base_dir = raw.pop("_base_dir", None)
    raw["mesh"]["size_um"] = size
    raw["time"].update({"end_s": end, "max_dt_s": max_dt, "write_interval_s": end / 4})
    scene = resolve(raw, base_dir=base_dir)
    case = root / f"size{size:g}-maxdt{max_dt:g}"
    make_case(scene, case, progress=lambda *_: None)
    started = time.perf_counter()
    code = foamrbc(["run", str(case)])
    wall = time.perf_counter() - started
    rows = RbcCase(case).steps()
    # compared at `at`, not at the end: the window is 75 um, and past ~80 ms the cell is close
    # enough to the outlet's imposed profile for L/D to feel it (0.63 -> 0.68 by 92 ms, where the
    # cell leaves the meshed stretch and the run stops)
    last = min(rows, key=lambda r: abs(float(r["time_s"]) - at))
    radius = scene["capillary"]["radius_um"] * layout.UM
    q = layout.flow_rate(scene)
    length = (scene["capillary"]["end_um"] - scene["capillary"]["start_um"]) * layout.UM
    poiseuille = 8 * scene["fluid"]["plasma_viscosity_Pa_s"] * length / (math.pi * radius**4)
    u_mean = q / (math.pi * radius**2)
    t_back = float(last["time_s"]) - 5e-3
    earlier = min(rows, key=lambda r: abs(float(r["time_s"]) - t_back))
    return {"exit": code, "wall": wall, "steps": len(rows), "remeshes": RbcCase(case).remesh_count(),
            "ld": float(last["aspect_ratio_0"]), "ld_5ms_before": float(earlier["aspect_ratio_0"]),
            "u_ratio": float(last["velocity_x_m_s_0"]) / u_mean,
            "resistance_ratio": float(last["resistance_Pa_s_m3"]) / poiseuille,
            "max_correction": max(abs(float(r["volume_correction_0"])) for r in rows), "case": case}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--end", type=float, default=0.06)
    ap.add_argument("--sizes", type=float, nargs="+", default=[0.7, 0.5])
    ap.add_argument("--max-dts", type=float, nargs="+", default=[2e-3, 1e-3])
    ap.add_argument("--at", type=float, default=None, help="compare the runs at this time [s] (default: --end)")
    args = ap.parse_args()
    root = Path(tempfile.mkdtemp(prefix="parachute-"))
    finest, smallest = min(args.sizes), min(args.max_dts)
    plan = [(s, smallest) for s in sorted(args.sizes, reverse=True)]
    plan += [(finest, dt) for dt in sorted(args.max_dts, reverse=True) if dt != smallest]
    at = args.end if args.at is None else args.at
    results = {key: run(root, *key, args.end, at) for key in plan}
    ref = results[(finest, smallest)]
    print(f"\nparachute at t = {at:g} s (runs to {args.end:g} s); reference size {finest:g} um, max dt {smallest:g} s; cases in {root}")
    print(f"{'size um':>7} {'max dt':>7} {'steps':>5} {'remesh':>6} {'wall s':>7} {'L/D':>7} {'dL/D 5ms':>9} "
          f"{'L/D diff':>9} {'Uc/Um':>7} {'Uc diff':>8} {'dp/Q / Pois':>11} {'max dV corr':>11}")
    for (size, dt), r in results.items():
        print(f"{size:7g} {dt:7.0e} {r['steps']:5d} {r['remeshes']:6d} {r['wall']:7.0f} {r['ld']:7.4f} "
              f"{r['ld'] - r['ld_5ms_before']:9.2e} {r['ld'] / ref['ld'] - 1:9.2e} {r['u_ratio']:7.4f} "
              f"{r['u_ratio'] / ref['u_ratio'] - 1:8.1e} {r['resistance_ratio']:11.4f} {r['max_correction']:11.2e}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
