"""PO2 step transients, in either engine, with half-times and 90 % times.

A step (PO2 before -> after) starts from hemoglobin at equilibrium with the
PO2 before; at t = 0 the dissolved O2 is set to the PO2 after and then

* ``fixed_po2``: held there (O2 supplied without limit, e.g. a cell in a
  well-stirred plasma) — SO2 relaxes to the equilibrium at the new PO2;
* ``closed_volume``: left alone in a closed volume with the cytosol's
  hemoglobin — binding (release) depletes (replenishes) the free O2, and SO2
  relaxes to the equilibrium fixed by conservation of total O2.

Both end states are known analytically (`mwc_equilibrium`), so the fraction
of the change reached at time t is measured against the exact final value,
not against the last computed point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .cantera_model import CANTERA_METHODS, integrate_cantera
from .mechanism import Mechanism
from .mwc_equilibrium import closed_volume_o2_molm3, equilibrium_hemoglobin_molm3, saturation
from .scipy_model import SCIPY_METHODS, MassActionModel, Trajectory, integrate

MODES = ("fixed_po2", "closed_volume")
ENGINES = {"scipy": SCIPY_METHODS, "cantera": CANTERA_METHODS}

#: The half-time search integrates to this many slowest time constants past
#: the step, so that 90 % is reached whatever φ is (e^-40 ≈ 4e-18).
_RELAXATION_TIMES_TO_INTEGRATE = 40.0


@dataclass(frozen=True)
class O2Step:
    name: str
    po2_before_mmHg: float
    po2_after_mmHg: float


@dataclass
class Transient:
    step: O2Step
    mode: str
    trajectory: Trajectory
    so2_initial: float
    so2_final: float
    o2_final_molm3: float
    half_time_s: float
    t90_s: float
    relaxation_time_s: float
    po2_mmHg: np.ndarray  # free O2 as partial pressure, at the output times


def initial_state(mech: Mechanism, step: O2Step, tetramer_molm3: float) -> tuple[float, np.ndarray]:
    """(dissolved O2 just after the step, hemoglobin in equilibrium with the PO2 before)."""
    o2_before = float(mech.o2_concentration_molm3(step.po2_before_mmHg))
    o2_after = float(mech.o2_concentration_molm3(step.po2_after_mmHg))
    return o2_after, equilibrium_hemoglobin_molm3(mech, o2_before, tetramer_molm3)


def final_state(mech: Mechanism, step: O2Step, mode: str, tetramer_molm3: float) -> tuple[float, float]:
    """(free O2, SO2) at the end of the transient, analytic."""
    o2_after, h0 = initial_state(mech, step, tetramer_molm3)
    if mode == "fixed_po2":
        return o2_after, float(saturation(mech, o2_after))
    total_o2 = o2_after + float(h0 @ mech.bound_o2_per_tetramer)
    o2 = closed_volume_o2_molm3(mech, tetramer_molm3, total_o2)
    return o2, float(saturation(mech, o2))


def model_for(mech: Mechanism, step: O2Step, mode: str) -> MassActionModel:
    if mode not in MODES:
        raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
    fixed = float(mech.o2_concentration_molm3(step.po2_after_mmHg)) if mode == "fixed_po2" else None
    return MassActionModel(mech, fixed_o2_molm3=fixed)


def relaxation_time_s(mech: Mechanism, step: O2Step, mode: str, tetramer_molm3: float) -> float:
    """Slowest time constant of the network linearised at the final equilibrium."""
    model = model_for(mech, step, mode)
    o2, _ = final_state(mech, step, mode, tetramer_molm3)
    h = equilibrium_hemoglobin_molm3(mech, o2, tetramer_molm3)
    return model.relaxation_time_s(model.state(o2, h))


def run_transient(
    mech: Mechanism,
    step: O2Step,
    mode: str,
    t_out_s: np.ndarray,
    tetramer_molm3: float,
    engine: str = "scipy",
    method: str = "Radau",
    rtol: float = 1e-8,
    atol: float = 1e-12,
    characteristic_times: bool = True,
) -> Transient:
    """Integrate one step; `characteristic_times` also finds t50 and t90 (needs a longer run)."""
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {tuple(ENGINES)}, got {engine!r}")
    o2_0, h0 = initial_state(mech, step, tetramer_molm3)
    o2_final, so2_final = final_state(mech, step, mode, tetramer_molm3)
    tau = relaxation_time_s(mech, step, mode, tetramer_molm3)
    t_end = _RELAXATION_TIMES_TO_INTEGRATE * tau if characteristic_times else None
    if engine == "scipy":
        model = model_for(mech, step, mode)
        traj = integrate(model, model.state(o2_0, h0), t_out_s, method=method, rtol=rtol, atol=atol, t_end_s=t_end)
    else:
        traj = integrate_cantera(mech, o2_0, h0, t_out_s, fixed_o2=(mode == "fixed_po2"), method=method,
                                 rtol=rtol, atol=atol, t_end_s=t_end, dense_points=800 if characteristic_times else 0)
    so2_initial = float(h0 @ mech.bound_o2_per_tetramer / (4 * h0.sum()))
    half = t90 = float("nan")
    if characteristic_times:
        t_last = max(float(t_out_s[-1]), t_end)
        half = time_to_fraction(traj, so2_initial, so2_final, 0.5, t_last)
        t90 = time_to_fraction(traj, so2_initial, so2_final, 0.9, t_last)
    po2 = mech.po2_mmHg(traj.o2_molm3)
    return Transient(step, mode, traj, so2_initial, so2_final, o2_final, half, t90, tau, po2)


def time_to_fraction(traj: Trajectory, so2_initial: float, so2_final: float, fraction: float, t_end_s: float) -> float:
    """First time at which SO2 has covered `fraction` of the change initial -> final."""
    if traj.dense_so2 is None:
        raise ValueError("the trajectory has no dense output")
    target = so2_initial + fraction * (so2_final - so2_initial)
    sign = np.sign(so2_final - so2_initial)
    gap = lambda t: sign * (traj.dense_so2(t) - target)
    grid = np.concatenate([[0.0], np.geomspace(t_end_s * 1e-12, t_end_s, 2000)])
    values = np.atleast_1d(gap(grid))
    after = np.nonzero(values >= 0)[0]
    if after.size == 0:
        return float("nan")
    k = after[0]
    if k == 0:
        return 0.0
    return float(brentq(lambda t: float(np.atleast_1d(gap(t))[0]), grid[k - 1], grid[k], xtol=1e-15, rtol=1e-12))
