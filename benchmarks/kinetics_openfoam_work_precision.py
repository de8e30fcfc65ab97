"""Work–precision of the OpenFOAM ODE engine (hemoglobinKinetics + libODE), measured in one run.

Same transients, output times, tolerance pairing and references as
`kinetics_work_precision.py` (the SciPy/Cantera benchmark), so the rows can
be read side by side:
  * the four transients of the kinetics scene (40 -> 100 and 100 -> 40 mmHg,
    PO2 held fixed and in a closed volume), output times as the scene's
    defaults, atol = 1e-4 · rtol mol/m³;
  * reference: exp(A t) h0 for fixed PO2 (exact), Radau at rtol 1e-13 for
    the closed volume.
Wall time is the utility's own timing of the integration loop (the
`hemoglobinKinetics::solve` calls), averaged over `--repeat` identical
integrations in one process: start-up and dictionary reading are paid once
per run by rbcFoam, not per cell, and are excluded (their size is printed).

Second table — cost per cell-step, the figure that matters for rbcFoam: a
cytosol cell is advanced by one `solve(c, Δt)` call per flow time step,
carrying its sub-step estimate.  For each flow step Δt the four transients
are run on a uniform grid over the first 50 ms (the slowest transient,
unloading at fixed PO2, has t90 ≈ 17 ms), the SO2 error is taken at every
step end, and the cost is the integration time divided by the number of
calls (calls on a cell in equilibrium, which return at once, included).

`openfoam_rows()` returns rows in the other benchmark's format
(engine, method, rtol, wall s, max |dSO2|) for the case its table is
extended with this engine.

Run:  .venv/bin/python benchmarks/kinetics_openfoam_work_precision.py [--quick]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from foamrbc.chemistry import load_mechanism
from foamrbc.chemistry.kinetics_scene import KINETICS_DEFAULTS, output_times_s
from foamrbc.chemistry.openfoam_engine import OPENFOAM_SOLVERS, default_tetramer_molm3, run_openfoam_case
from foamrbc.chemistry.scipy_model import integrate
from foamrbc.chemistry.transients import O2Step, initial_state, model_for
from foamrbc.foam import build, find_installation

#: As in kinetics_work_precision.py: 10x below the 1e-5 the engines must agree to.
TARGET_SO2_ERROR = 1e-6
#: Flow time steps of the cost-per-cell-step table [s]
FLOW_STEPS_S = (1e-5, 1e-4, 1e-3)
CELL_STEP_WINDOW_S = 0.05


def transients():
    for name, (before, after) in KINETICS_DEFAULTS["steps_mmHg"].items():
        for mode in ("fixed_po2", "closed_volume"):
            yield O2Step(name, before, after), mode


def reference_so2(mech, step, mode, t_out, tetramer):
    o2_0, h0 = initial_state(mech, step, tetramer)
    model = model_for(mech, step, mode)
    if mode == "fixed_po2":
        return model.so2(model.linear_solution(h0, t_out))
    return integrate(model, model.state(o2_0, h0), t_out, method="Radau", rtol=1e-13, atol=1e-17).so2


def _measure(mech, t_out, tetramer, refs, solver, rtol, repeat, env, workdir):
    """Summed integration wall time per run, max SO2 error, and the work counts, over the four transients."""
    wall, err, calls, n_f, n_j = 0.0, 0.0, 0, 0, 0
    for step, mode in transients():
        run = run_openfoam_case(mech, mode, step.po2_before_mmHg, step.po2_after_mmHg, t_out, solver=solver,
                                rtol=rtol, atol=1e-4 * rtol, workdir=workdir, tetramer_molm3=tetramer,
                                repeat=repeat, env=env)
        wall += run.wall_time_per_run_s
        err = max(err, float(np.abs(run.so2 - refs[(step.name, mode)]).max()))
        calls += run.n_solve_calls // run.repeat
        n_f += run.n_derivatives // run.repeat
        n_j += run.n_jacobians // run.repeat
    return wall, err, calls, n_f, n_j


def openfoam_rows(mech, t_out, tetramer, refs, rtols, repeat=20, env=None, workdir=None):
    """Rows (engine, method, rtol, wall s, max |dSO2|) on the scene's output grid."""
    env, workdir = _env_and_dir(env, workdir)
    rows = []
    for solver in OPENFOAM_SOLVERS:
        for rtol in rtols:
            wall, err, *_ = _measure(mech, t_out, tetramer, refs, solver, rtol, repeat, env, workdir)
            rows.append(("openfoam", solver, rtol, wall, err))
    return rows


def _env_and_dir(env, workdir):
    if env is None:
        bd = build(progress=lambda *_: None)
        env = find_installation().runtime_env(bd.bin, bd.lib)
    if workdir is None:
        workdir = Path(tempfile.mkdtemp(prefix="foamrbc-hb-bench-"))
    return env, workdir


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer tolerances and repeats")
    parser.add_argument("--repeat", type=int, default=None, help="integrations per timing (default 20, quick 3)")
    args = parser.parse_args()
    rtols = [1e-4, 1e-6, 1e-8] if args.quick else [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
    repeat = args.repeat or (3 if args.quick else 20)

    mech = load_mechanism()
    tetramer = default_tetramer_molm3()
    t_out = output_times_s(KINETICS_DEFAULTS["times"])
    env, workdir = _env_and_dir(None, None)
    refs = {(s.name, m): reference_so2(mech, s, m, t_out, tetramer) for s, m in transients()}

    start = time.perf_counter()
    run_openfoam_case(mech, "fixed_po2", 40.0, 100.0, [0.0], workdir=workdir, env=env)
    startup = time.perf_counter() - start
    print(f"4 transients, {t_out.size} output times to {t_out[-1]:g} s, phi = {mech.phi}; "
          f"integration time averaged over {repeat} runs in one process "
          f"(one utility run incl. case writing and start-up: {startup * 1e3:.0f} ms, not counted)\n")

    print(f"{'solver':13s} {'rtol':>7s} {'atol':>7s} {'wall (ms)':>10s} {'max |dSO2|':>11s} "
          f"{'calls':>6s} {'f evals':>8s} {'J evals':>8s}")
    table = []
    for solver in OPENFOAM_SOLVERS:
        for rtol in rtols:
            wall, err, calls, n_f, n_j = _measure(mech, t_out, tetramer, refs, solver, rtol, repeat, env, workdir)
            table.append((solver, rtol, wall, err))
            print(f"{solver:13s} {rtol:7.0e} {1e-4 * rtol:7.0e} {wall * 1e3:10.3f} {err:11.1e} "
                  f"{calls:6d} {n_f:8d} {n_j:8d}", flush=True)
    ok = [r for r in table if r[3] <= TARGET_SO2_ERROR]
    if ok:
        best = min(ok, key=lambda r: r[2])
        print(f"\nfastest with max |dSO2| <= {TARGET_SO2_ERROR:g} on all four transients: {best[0]} rtol "
              f"{best[1]:.0e} ({best[2] * 1e3:.3f} ms, error {best[3]:.1e})")

    print(f"\nCost per cell-step: one solve(c, dt) per flow step over the first {CELL_STEP_WINDOW_S * 1e3:g} ms "
          f"of the four transients; error at every step end")
    print(f"{'dt (s)':>7s} {'solver':13s} {'rtol':>7s} {'us/cell-step':>13s} {'max |dSO2|':>11s} "
          f"{'f/step':>7s} {'J/step':>7s}")
    best_per_dt = {}
    for dt in FLOW_STEPS_S:
        grid = np.linspace(0.0, CELL_STEP_WINDOW_S, int(round(CELL_STEP_WINDOW_S / dt)) + 1)
        grid_refs = {(s.name, m): reference_so2(mech, s, m, grid, tetramer) for s, m in transients()}
        # fewer repeats on the long grids keeps the run short; the calls are many anyway
        reps = max(1, repeat // 4) if dt < 1e-4 else repeat
        for solver in OPENFOAM_SOLVERS:
            for rtol in (1e-4, 1e-6, 1e-8):
                wall, err, calls, n_f, n_j = _measure(mech, grid, tetramer, grid_refs, solver, rtol, reps, env,
                                                      workdir)
                per_step = wall / calls
                print(f"{dt:7.0e} {solver:13s} {rtol:7.0e} {per_step * 1e6:13.3f} {err:11.1e} "
                      f"{n_f / calls:7.2f} {n_j / calls:7.2f}", flush=True)
                if err <= TARGET_SO2_ERROR and per_step < best_per_dt.get(dt, (np.inf,))[0]:
                    best_per_dt[dt] = (per_step, solver, rtol, err)
    print()
    for dt, (per_step, solver, rtol, err) in best_per_dt.items():
        print(f"dt = {dt:.0e} s: cheapest at max |dSO2| <= {TARGET_SO2_ERROR:g}: {solver} rtol {rtol:.0e}, "
              f"{per_step * 1e6:.2f} us per cell-step (error {err:.1e})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
