"""Work–precision of the hemoglobin kinetics engines, measured in one run.

For every engine/ODE method and relative tolerance, integrate the four
transients of the kinetics scene (40 -> 100 and 100 -> 40 mmHg, with PO2
held fixed and in a closed volume; output times as the scene's defaults)
and report the summed wall time and the largest SO2 error at any output
time against a reference:
  * fixed PO2: the exact solution exp(A t) h0 of the linear system;
  * closed volume: Radau at rtol 1e-13, itself checked against Cantera
    at rtol 1e-13 (the difference is printed).
Absolute tolerance is tied to the relative one, atol = 1e-4 · rtol mol/m³
(the scene's default pair is rtol 1e-8, atol 1e-12).  Wall time is the
best of a few repeats, so that one-off costs (imports, caches) do not count;
model set-up (building the network, parsing the Cantera YAML) is excluded.

Run:  .venv/bin/python benchmarks/kinetics_work_precision.py [--quick]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from foamrbc.chemistry import load_mechanism
from foamrbc.chemistry.cantera_model import cantera_phase, integrate_cantera
from foamrbc.chemistry.kinetics_scene import KINETICS_DEFAULTS, output_times_s
from foamrbc.chemistry.scipy_model import integrate
from foamrbc.chemistry.transients import O2Step, initial_state, model_for

#: SO2 error accepted for the recommended default: 10x below the 1e-5 the
#: engines must agree to, so the choice leaves room for the cross-check.
TARGET_SO2_ERROR = 1e-6

ENGINES = [
    ("scipy", "Radau", True),
    ("scipy", "BDF", True),
    ("scipy", "LSODA", True),
    ("scipy", "BDF", False),
    ("cantera", "CVODES", True),
    ("cantera", "CVODES-GMRES", True),
]


def cases(mech, tetramer):
    for name, (before, after) in KINETICS_DEFAULTS["steps_mmHg"].items():
        step = O2Step(name, before, after)
        for mode in ("fixed_po2", "closed_volume"):
            yield step, mode


def run_one(mech, step, mode, t_out, tetramer, engine, method, analytic_jacobian, rtol, atol):
    """(wall time of the integration alone, SO2 at t_out)."""
    o2_0, h0 = initial_state(mech, step, tetramer)
    if engine == "scipy":
        model = model_for(mech, step, mode)
        y0 = model.state(o2_0, h0)
        start = time.perf_counter()
        traj = integrate(model, y0, t_out, method=method, rtol=rtol, atol=atol, analytic_jacobian=analytic_jacobian)
        return time.perf_counter() - start, traj.so2
    fixed = mode == "fixed_po2"
    phase = cantera_phase(mech, fixed, o2_0)
    start = time.perf_counter()
    traj = integrate_cantera(mech, o2_0, h0, t_out, fixed_o2=fixed, method=method, rtol=rtol, atol=atol, phase=phase)
    return time.perf_counter() - start, traj.so2


def reference(mech, step, mode, t_out, tetramer):
    o2_0, h0 = initial_state(mech, step, tetramer)
    model = model_for(mech, step, mode)
    if mode == "fixed_po2":
        return model.so2(model.linear_solution(h0, t_out)), None
    ref = integrate(model, model.state(o2_0, h0), t_out, method="Radau", rtol=1e-13, atol=1e-17).so2
    check = integrate_cantera(mech, o2_0, h0, t_out, fixed_o2=False, rtol=1e-13, atol=1e-17).so2
    return ref, float(np.abs(ref - check).max())


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="one repeat, fewer tolerances")
    args = parser.parse_args()
    rtols = [1e-4, 1e-6, 1e-8] if args.quick else [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
    repeats = 1 if args.quick else 3

    mech = load_mechanism()
    tetramer = KINETICS_DEFAULTS["closed_volume"]["heme_molm3"] / 4
    t_out = output_times_s(KINETICS_DEFAULTS["times"])
    all_cases = list(cases(mech, tetramer))
    refs = {}
    for step, mode in all_cases:
        refs[(step.name, mode)], check = reference(mech, step, mode, t_out, tetramer)
        if check is not None:
            print(f"reference {step.name}/{mode}: Radau vs Cantera at rtol 1e-13 differ by {check:.1e} in SO2")
    print(f"{len(all_cases)} transients, {t_out.size} output times to {t_out[-1]:g} s, "
          f"phi = {mech.phi}, best of {repeats}\n")

    rows = []
    # the exact solution is itself a fixed-PO2 engine: time it too
    wall = 0.0
    for step, mode in all_cases:
        if mode != "fixed_po2":
            continue
        o2_0, h0 = initial_state(mech, step, tetramer)
        model = model_for(mech, step, mode)
        best = min(_timed(lambda: model.linear_solution(h0, t_out)) for _ in range(repeats))
        wall += best
    rows.append(("scipy", "expm (exact, fixed PO2 only)", float("nan"), wall, 0.0))

    for engine, method, analytic in ENGINES:
        label = method + ("" if analytic or engine == "cantera" else " (FD Jacobian)")
        for rtol in rtols:
            atol = 1e-4 * rtol
            wall, err = 0.0, 0.0
            for step, mode in all_cases:
                best = float("inf")
                for _ in range(repeats):
                    dt, so2 = run_one(mech, step, mode, t_out, tetramer, engine, method, analytic, rtol, atol)
                    best = min(best, dt)
                wall += best
                err = max(err, float(np.abs(so2 - refs[(step.name, mode)]).max()))
            rows.append((engine, label, rtol, wall, err))
            print(f"  measured {engine:8s} {label:22s} rtol {rtol:7.0e}", flush=True)

    # OpenFOAM's libODE solvers (the engine rbcFoam uses per cytosol cell), same grid and references
    import shutil
    if shutil.which("checkMesh"):
        import sys
        from pathlib import Path

        sys.path.insert(0, str(Path(__file__).resolve().parent))
        from kinetics_openfoam_work_precision import openfoam_rows

        rows += openfoam_rows(mech, t_out, tetramer, refs, rtols)
    else:
        print("  (OpenFOAM not installed: no OpenFOAM rows)")

    print()
    print(f"{'engine':8s} {'method':30s} {'rtol':>8s} {'atol':>8s} {'wall (ms)':>10s} {'max |dSO2|':>11s}")
    for engine, label, rtol, wall, err in rows:
        r = "—" if np.isnan(rtol) else f"{rtol:.0e}"
        a = "—" if np.isnan(rtol) else f"{1e-4 * rtol:.0e}"
        print(f"{engine:8s} {label:30s} {r:>8s} {a:>8s} {wall * 1e3:10.2f} {err:11.1e}")

    general = [r for r in rows if not np.isnan(r[2]) and r[4] <= TARGET_SO2_ERROR]
    print()
    if general:
        best = min(general, key=lambda r: r[3])
        scipy_rows = [r for r in general if r[0] == "scipy"]
        print(f"recommended default (fastest with max |dSO2| <= {TARGET_SO2_ERROR:g} on all four transients): "
              f"{best[0]} {best[1]} rtol {best[2]:.0e} atol {1e-4 * best[2]:.0e} mol/m3 "
              f"({best[3] * 1e3:.1f} ms, error {best[4]:.1e})")
        if scipy_rows and best[0] != "scipy":
            b = min(scipy_rows, key=lambda r: r[3])
            print(f"fastest SciPy choice: {b[1]} rtol {b[2]:.0e} ({b[3] * 1e3:.1f} ms, error {b[4]:.1e})")
    else:
        print(f"no engine reached max |dSO2| <= {TARGET_SO2_ERROR:g}")
    return 0


def _timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


if __name__ == "__main__":
    raise SystemExit(main())
