"""Inflation of a thick incompressible Yeoh shell: rbcFoam's outer radius against the exact one.

The shell A = 1 µm .. B = 1.5 µm (G0 = 56.5 Pa, C = G0/30) is loaded by the internal pressure P
for which the exact quasi-static outer radius is b = stretch × B (radial equilibrium of the
incompressible shell, foamrbc.verification.shell), from rest; rbcFoam runs to the end time and the
outer radius is the mean distance of the outer surface's mesh points from the centre. One row per
(stretch, layers across the shell); the angular cells are ``--angular-factor`` × layers, so the
shell's cells keep their shape under refinement. Runs one solver at a time.

    .venv/bin/python benchmarks/rbcfoam_shell_inflation.py [--stretch 1.1 1.3] [--layers 2 3 4 6 8]
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
from pathlib import Path

from foamrbc.foam import build
from foamrbc.verification.shell import OUTER_RADIUS, make_shell_case, run_shell_case

UM = 1e-6


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stretch", type=float, nargs="+", default=[1.1, 1.3])
    ap.add_argument("--layers", type=int, nargs="+", default=[2, 3, 4, 6, 8])
    ap.add_argument("--angular-factor", type=int, default=8, help="angular cells per shell layer")
    ap.add_argument("--end-s", type=float, default=0.01, help="simulated time of each run [s]")
    ap.add_argument("--max-dt-s", type=float, default=2e-4)
    ap.add_argument("--tolerance", type=float, default=1e-3, help="outer and residual tolerance")
    ap.add_argument("--source-um", type=float, default=0.6, help="radius of the source sphere [µm]")
    ap.add_argument("--work", type=Path, help="keep the cases here (default: a temporary directory)")
    args = ap.parse_args()

    build(progress=lambda *_: None)
    work = args.work or Path(tempfile.mkdtemp(prefix="shell-inflation-"))
    work.mkdir(parents=True, exist_ok=True)
    header = (f"{'b/B':>5} {'layers':>6} {'angles':>6} {'cells':>6} {'P [Pa]':>8} {'b exact':>9} {'b':>9} "
              f"{'error':>9} {'err/disp':>9} {'spheric.':>9} {'drift':>9} {'dV shell':>9} {'state':>8} "
              f"{'t [ms]':>7} {'retries':>7} {'wall s':>7}")
    print(header, flush=True)
    for stretch in args.stretch:
        for layers in args.layers:
            case = work / f"shell-{stretch:g}-L{layers}"
            if case.exists():
                shutil.rmtree(case)
            shell = make_shell_case(case, stretch=stretch, layers=layers,
                                    angular_cells=args.angular_factor * layers, end_s=args.end_s,
                                    max_dt_s=args.max_dt_s, tolerance=args.tolerance,
                                    source_radius=args.source_um * UM)
            r = run_shell_case(shell)
            s = r["shape"]
            print(f"{stretch:5.2f} {layers:6d} {shell.angular_cells:6d} {shell.n_cells:6d} {shell.pressure_Pa:8.4f} "
                  f"{shell.exact_outer_radius_m / UM:9.5f} {s.outer_mean_m / UM:9.5f} {r['relative_error']:+9.2e} "
                  f"{r['displacement_error']:+9.2e} {s.sphericity_deviation:9.2e} {r['drift']:+9.1e} "
                  f"{r['membrane_volume_change']:+9.1e} {r['state']:>8} {r['time_s'] * 1e3:7.3f} "
                  f"{r['retries']:7d} {r['wall_s']:7.0f}", flush=True)
    print(f"\nb: mean distance of the outer surface points from the centre; error = b/b_exact - 1; "
          f"err/disp = (b - b_exact)/(b_exact - B), B = {OUTER_RADIUS / UM:g} µm; sphericity = (max - min)/mean "
          f"of that distance; drift = change of the equatorial radius over the last fifth of the run; "
          f"dV shell = relative change of the shell's volume (the material is incompressible). Cases in {work}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
