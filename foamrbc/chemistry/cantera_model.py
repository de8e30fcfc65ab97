"""Cantera engine: the generated mechanism in an isothermal rigid closed reactor.

An `IdealGasMoleReactor` with the energy equation off integrates species
moles (kmol) in a fixed 1 m³ volume, so its state is the concentration
vector itself and absolute tolerances carry over from the SciPy engine by
a factor 1e-3 (mol -> kmol).  CVODES (BDF) does the time stepping, either
with a dense finite-difference Jacobian (Cantera's default) or with GMRES
and Cantera's sparse analytic "adaptive" preconditioner.

Each call builds its own `Solution`: reactors share their phase object
with the caller (``clone=False``; cloning would be cleaner but Cantera 3.2
loses the custom "Hb" element when it clones), so reuse would carry one
run's final state into the next.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import PchipInterpolator

from .cantera_export import SOLVENT, cantera_yaml
from .mechanism import Mechanism
from .scipy_model import Trajectory

CANTERA_METHODS = ("CVODES", "CVODES-GMRES")

#: Carrier concentration, mol/m³: the water of the cytosol (≈ 0.72 g/mL,
#: [L] RBC water content ~ 70 %).  It only fixes the container's mass.
SOLVENT_MOLM3 = 40.0e3


def cantera_phase(mech: Mechanism, fixed_o2: bool, o2_molm3: float):
    """A new Cantera Solution for one run (fixed_o2 selects the pseudo-first-order mechanism)."""
    import cantera as ct  # imported here so the rest of foamrbc works without it

    if fixed_o2:
        return ct.Solution(yaml=cantera_yaml(mech, "fixed_po2", o2_molm3))
    return ct.Solution(yaml=cantera_yaml(mech, "closed"))


def integrate_cantera(
    mech: Mechanism,
    o2_molm3: float,
    hemoglobin0_molm3: np.ndarray,
    t_out_s: np.ndarray,
    fixed_o2: bool,
    method: str = "CVODES",
    rtol: float = 1e-8,
    atol: float = 1e-12,
    t_end_s: float | None = None,
    dense_points: int = 0,
    phase=None,
) -> Trajectory:
    """Run one transient from t = 0 and report at `t_out_s`.

    o2_molm3: dissolved O2 at t = 0 (after a step); held there if `fixed_o2`,
    which selects the pseudo-first-order mechanism.
    dense_points > 0 also advances over that many log-spaced times up to
    `t_end_s` and returns a monotone cubic interpolant of SO2 for half-time
    searches (Cantera has no dense output of its own in Python).
    atol: absolute tolerance in mol/m³, as for the SciPy engine.
    phase: a fresh `cantera_phase(...)` to use (lets a benchmark keep the
    YAML parsing out of its timing); it is consumed by the run.
    """
    import cantera as ct

    if method not in CANTERA_METHODS:
        raise ValueError(f"method must be one of {CANTERA_METHODS}, got {method!r}")
    gas = phase if phase is not None else cantera_phase(mech, fixed_o2, o2_molm3)
    names = [s.name for s in mech.hemoglobin_species]
    heme_index = np.array([gas.species_index(n) for n in names])
    o2_index = None if fixed_o2 else gas.species_index(mech.o2_name)

    c_molm3 = np.zeros(gas.n_species)
    c_molm3[gas.species_index(SOLVENT)] = SOLVENT_MOLM3
    c_molm3[heme_index] = hemoglobin0_molm3
    if o2_index is not None:
        c_molm3[o2_index] = o2_molm3
    mass_kg_per_kmol = gas.molecular_weights
    rho = float((c_molm3 * 1e-3 * mass_kg_per_kmol).sum())
    gas.TDY = mech.temperature_K, rho, c_molm3 * 1e-3 * mass_kg_per_kmol / rho

    reactor = ct.IdealGasMoleReactor(gas, energy="off", clone=False)
    reactor.volume = 1.0
    net = ct.ReactorNet([reactor])
    net.rtol = rtol
    net.atol = atol * 1e-3  # mol/m³ in 1 m³ -> kmol
    if method == "CVODES-GMRES":
        net.preconditioner = ct.AdaptivePreconditioner()

    t_out_s = np.asarray(t_out_s, dtype=float)
    times = t_out_s
    if dense_points:
        t_end = float(max(t_out_s[-1], t_end_s or 0.0))
        first = t_out_s[t_out_s > 0].min() if np.any(t_out_s > 0) else t_end * 1e-6
        times = np.union1d(t_out_s, np.geomspace(min(first, t_end) * 0.1, t_end, dense_points))

    conc = np.empty((times.size, gas.n_species))
    for k, t in enumerate(times):
        if t > 0:
            net.advance(t)
        conc[k] = reactor.phase.concentrations * 1e3  # kmol/m³ -> mol/m³
    heme = conc[:, heme_index]
    so2_all = (heme @ mech.bound_o2_per_tetramer) / (4.0 * heme.sum(axis=1))
    at_out = np.searchsorted(times, t_out_s)
    o2 = np.full(times.size, o2_molm3) if fixed_o2 else conc[:, o2_index]
    stats = net.solver_stats
    dense = None
    if dense_points:
        interpolant = PchipInterpolator(times, so2_all)
        dense = lambda t: np.atleast_1d(interpolant(t))
    return Trajectory(
        t_s=t_out_s,
        o2_molm3=o2[at_out],
        hemoglobin_molm3=heme[at_out],
        so2=so2_all[at_out],
        engine="cantera",
        method=method,
        rtol=rtol,
        atol=atol,
        dense_so2=dense,
        n_rhs=int(stats.get("rhs_evals", 0)),
        n_jacobian=int(stats.get("jac_evals", 0) + stats.get("prec_evals", 0)),
        n_lu=int(stats.get("lin_solve_setups", 0)),
    )
