"""Analytic MWC equilibrium: species distribution, SO2(PO2), P50, Hill n.

With x = [O2]/K_R and the statistical factors of the scheme, detailed
balance gives R_i ∝ C(4,i) x^i and T_i ∝ L0 C(4,i) (c x)^i, hence

    SO2 = [x(1+x)³ + L0 c x (1+cx)³] / [(1+x)⁴ + L0 (1+cx)⁴].

This is the reference the kinetic engines are tested against; it uses the
calibrated K_R of the mechanism and nothing about rates.
"""

from __future__ import annotations

from math import comb

import numpy as np
from scipy.optimize import brentq

from .mechanism import N_SITES, Mechanism


def _x(mech: Mechanism, o2_molm3) -> np.ndarray:
    return np.asarray(o2_molm3, dtype=float) / mech.K_R_molm3


def _partition(mech: Mechanism, x):
    return (1 + x) ** 4 + mech.L0 * (1 + mech.c * x) ** 4


def _bound_sum(mech: Mechanism, x):
    """Σ i·(weight of H_i) / 4, the numerator of SO2."""
    c = mech.c
    return x * (1 + x) ** 3 + mech.L0 * c * x * (1 + c * x) ** 3


def saturation(mech: Mechanism, o2_molm3) -> np.ndarray:
    """Equilibrium SO2 at dissolved O2 concentration `o2_molm3` (mol/m³)."""
    x = _x(mech, o2_molm3)
    return _bound_sum(mech, x) / _partition(mech, x)


def saturation_at_po2(mech: Mechanism, po2_mmHg) -> np.ndarray:
    return saturation(mech, mech.o2_concentration_molm3(po2_mmHg))


def species_fractions(mech: Mechanism, o2_molm3: float) -> np.ndarray:
    """Equilibrium fraction of tetramers in each species, `hemoglobin_species` order."""
    x = float(_x(mech, o2_molm3))
    weights = []
    for s in mech.hemoglobin_species:
        i = s.bound_o2
        w = comb(N_SITES, i) * x**i
        weights.append(w if s.state == "R" else mech.L0 * mech.c**i * w)
    weights = np.array(weights)
    return weights / weights.sum()


def equilibrium_hemoglobin_molm3(mech: Mechanism, o2_molm3: float, tetramer_molm3: float) -> np.ndarray:
    return tetramer_molm3 * species_fractions(mech, o2_molm3)


def hill_coefficient(mech: Mechanism, po2_mmHg) -> np.ndarray:
    """d ln(S/(1-S)) / d ln PO2, analytic."""
    x = _x(mech, mech.o2_concentration_molm3(po2_mmHg))
    L, c = mech.L0, mech.c
    N = _bound_sum(mech, x)
    Z = _partition(mech, x)
    dN = (1 + x) ** 3 + 3 * x * (1 + x) ** 2 + L * c * ((1 + c * x) ** 3 + 3 * c * x * (1 + c * x) ** 2)
    dZ = 4 * (1 + x) ** 3 + 4 * L * c * (1 + c * x) ** 3
    S = N / Z
    dS = (dN * Z - N * dZ) / Z**2
    return x * dS / (S * (1 - S))


def po2_at_saturation_mmHg(mech: Mechanism, so2: float) -> float:
    """Inverse of the equilibrium curve (SO2 is monotonic in PO2)."""
    if not 0 < so2 < 1:
        raise ValueError(f"saturation must lie in (0, 1), got {so2}")
    f = lambda log_p: float(saturation_at_po2(mech, np.exp(log_p))) - so2
    return float(np.exp(brentq(f, np.log(1e-6), np.log(1e6), xtol=1e-14, rtol=1e-15)))


def p50_mmHg(mech: Mechanism) -> float:
    return po2_at_saturation_mmHg(mech, 0.5)


def closed_volume_o2_molm3(mech: Mechanism, tetramer_molm3: float, total_o2_molm3: float) -> float:
    """Free O2 at equilibrium of a closed volume holding `total_o2_molm3` (free + bound).

    Conservation: [O2] + 4·H·SO2([O2]) = total, monotonic in [O2].
    """
    f = lambda o2: o2 + 4 * tetramer_molm3 * float(saturation(mech, o2)) - total_o2_molm3
    return float(brentq(f, 0.0, total_o2_molm3, xtol=1e-16 * max(total_o2_molm3, 1.0), rtol=1e-15))
