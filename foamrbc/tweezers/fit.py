"""The measured diameters and the modulus fit.

At a fixed ratio C/G0 every stiffness of the model (membrane, bending through the thickness, the
penalties) scales with mu0 = G0 h0, and the loads are only the bead force: the equilibrium at force
F and modulus mu0 is the one at F mu_ref/mu0 and mu_ref. So one computed ramp D(F; mu_ref), far
enough in F, gives the curves of every mu0 at once:  D(F; mu0) = D(F mu_ref / mu0; mu_ref).

The fit minimises chi^2 = sum ((D_model - D_mean) / s)^2 over D_A and D_T at the measured forces
F > 0, with s the half-width of the error bar; the band is the range of mu0 whose curves stay
inside every error bar (F = 0 included).
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources

import numpy as np
from scipy.interpolate import PchipInterpolator
from scipy.optimize import minimize_scalar


@dataclass(frozen=True)
class Measurements:
    name: str
    citation: str
    force_pN: np.ndarray
    axial_um: np.ndarray
    transverse_um: np.ndarray
    axial_bar_um: np.ndarray | None  # (n, 2): low, high
    transverse_bar_um: np.ndarray | None


def _read(name: str):
    text = resources.files("foamrbc.tweezers").joinpath("data", name).read_text()
    comments = [line[1:].strip() for line in text.splitlines() if line.startswith("#")]
    rows = [line for line in text.splitlines() if line and not line.startswith("#")]
    header = rows[0].split(",")
    values = np.array([[float(v) for v in r.split(",")] for r in rows[1:]])
    return comments, {h: values[:, i] for i, h in enumerate(header)}


def mills2004() -> Measurements:
    comments, c = _read("mills2004.csv")
    return Measurements("Mills et al. 2004", " ".join(comments[2:5]), c["force_pN"], c["axial_um"], c["transverse_um"],
                        np.column_stack([c["axial_low_um"], c["axial_high_um"]]),
                        np.column_stack([c["transverse_low_um"], c["transverse_high_um"]]))


def suresh2005() -> Measurements:
    comments, c = _read("suresh2005.csv")
    return Measurements("Suresh et al. 2005", " ".join(comments[2:5]), c["force_pN"], c["axial_um"],
                        c["transverse_um"], None, None)


class ScaledCurves:
    """D_A(F) and D_T(F) at any mu0 from one ramp computed at mu_ref."""

    def __init__(self, forces_pN, axial_um, transverse_um, reference_modulus_uN_m: float):
        f = np.asarray(forces_pN, dtype=float)
        self.max_force = float(f.max())
        self.reference = float(reference_modulus_uN_m)
        self._axial = PchipInterpolator(f, axial_um)
        self._transverse = PchipInterpolator(f, transverse_um)

    def reach(self, modulus_uN_m: float) -> float:
        """The largest force at which the curves of this modulus are known [pN]."""
        return self.max_force * modulus_uN_m / self.reference

    def __call__(self, force_pN, modulus_uN_m: float):
        scaled = np.asarray(force_pN, dtype=float) * self.reference / modulus_uN_m
        if np.any(scaled > self.max_force * (1 + 1e-12)):
            raise ValueError(f"mu0 = {modulus_uN_m:g} uN/m needs the ramp to {scaled.max():.4g} pN at "
                             f"{self.reference:g} uN/m; it reaches {self.max_force:.4g} pN")
        return self._axial(scaled), self._transverse(scaled)


@dataclass(frozen=True)
class ModulusFit:
    best_uN_m: float
    chi2_per_point: float
    band_uN_m: tuple[float, float] | None  # None: no modulus keeps every point inside the bars
    searched_uN_m: tuple[float, float]


def fit_modulus(curves: ScaledCurves, data: Measurements, low: float, high: float) -> ModulusFit:
    loaded = data.force_pN > 0
    f = data.force_pN[loaded]
    sa = 0.5 * np.diff(data.axial_bar_um[loaded], axis=1).ravel()
    st = 0.5 * np.diff(data.transverse_bar_um[loaded], axis=1).ravel()
    low = max(low, data.force_pN.max() * curves.reference / curves.max_force)

    def chi2(mu):
        da, dt = curves(f, mu)
        return float(np.sum(((da - data.axial_um[loaded]) / sa) ** 2 + ((dt - data.transverse_um[loaded]) / st) ** 2))

    grid = np.geomspace(low, high, 400)
    values = np.array([chi2(m) for m in grid])
    i = int(np.argmin(values))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    best = minimize_scalar(chi2, bounds=(lo, hi), method="bounded", options={"xatol": 1e-6}).x if hi > lo else grid[i]

    def inside(mu):
        da, dt = curves(data.force_pN, mu)
        return bool(np.all((da >= data.axial_bar_um[:, 0]) & (da <= data.axial_bar_um[:, 1])
                           & (dt >= data.transverse_bar_um[:, 0]) & (dt <= data.transverse_bar_um[:, 1])))

    ok = np.array([inside(m) for m in grid])
    band = (float(grid[ok].min()), float(grid[ok].max())) if ok.any() else None
    return ModulusFit(float(best), chi2(best) / (2 * len(f)), band, (float(low), float(high)))
