"""Newton's method for the quasi-static membrane: the solid, its cavity, dead loads and held nodes.

Find the node positions x (and the cavity pressure p) with

    f_int(x) - p dV/dx - f_ext = 0        on the free degrees of freedom,
    V(x) = V0                              (the enclosed cytosol is incompressible),

or, with the pressure prescribed instead of the volume, the first equation alone. Each Newton step
solves the bordered system by two solves with one sparse LU factorisation of the tangent
K - p d^2V/dx^2 (the Schur complement of the volume row is a scalar). A step that inverts an element
or makes the residual grow is halved. Between converged Newton solves, the element multipliers of
the incompressible solid are updated (``hexahedra``) until every element keeps its volume.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from .enclosed_volume import EnclosedVolume
from .hexahedra import HexSolid


class NoEquilibrium(RuntimeError):
    """Newton's method did not converge (the caller may take a smaller load step)."""


@dataclass
class Equilibrium:
    x: np.ndarray
    pressure: float
    newton_iterations: int
    uzawa_iterations: int
    volume: float
    max_element_volume_error: float
    residual: float
    multipliers: np.ndarray


class MembraneProblem:
    """The membrane solid around a cavity, with some nodes held and dead loads on others.

    ``kappa_factor`` sets the augmented-Lagrangian penalty as a multiple of the shear modulus: large
    enough that the multiplier updates converge in a few rounds, small enough that the tangent stays
    well conditioned.
    """

    def __init__(self, solid: HexSolid, law, cavity: EnclosedVolume | None, held_nodes=(),
                 held_components=None, kappa_factor: float = 1.0e3):
        self.solid, self.law, self.cavity = solid, law, cavity
        self.kappa = kappa_factor * law.shear_modulus
        fixed = np.zeros(solid.n_dofs, dtype=bool)
        held_nodes = np.asarray(held_nodes, dtype=np.int64)
        fixed[(3 * held_nodes[:, None] + np.arange(3)).ravel()] = True
        if held_components is not None:  # (node, component) pairs held, e.g. to remove rigid motions
            hc = np.asarray(held_components, dtype=np.int64).reshape(-1, 2)
            fixed[3 * hc[:, 0] + hc[:, 1]] = True
        self.free = np.flatnonzero(~fixed)
        self.multipliers = np.zeros(len(solid.hexes))

    # -- one Newton solve ----------------------------------------------------------------------

    def _residual(self, x, pressure, loads, tangent):
        energy, f_int, coo, jmin = self.solid.evaluate(x, self.law, self.kappa, self.multipliers, tangent)
        if f_int is None:
            return None
        r = f_int - loads
        g = None
        K = None
        if self.cavity is not None:
            g = self.cavity.gradient(x)
            r = r - pressure * g
        if tangent:
            rows, cols, vals = coo
            if self.cavity is not None and pressure != 0.0:
                hr, hc, hv = self.cavity.hessian(x)
                rows, cols, vals = (np.concatenate([rows, hr]), np.concatenate([cols, hc]),
                                    np.concatenate([vals, -pressure * hv]))
            n = self.solid.n_dofs
            K = sp.csc_matrix((vals, (rows, cols)), shape=(n, n))[self.free][:, self.free]
        return r, g, K

    def _newton(self, x, pressure, loads, target_volume, force_tol, volume_tol, max_iterations):
        free = self.free
        x = x.copy()
        norm = None
        for it in range(1, max_iterations + 1):
            state = self._residual(x, pressure, loads, tangent=True)
            if state is None:
                raise NoEquilibrium("an element is inverted at the start of the Newton solve")
            r, g, K = state
            c = self.cavity.value(x) - target_volume if target_volume is not None else 0.0
            norm = max(np.abs(r[free]).max(), 0.0)
            if norm <= force_tol and abs(c) <= volume_tol:
                return x, pressure, it - 1, norm
            # the tangent is symmetric: a symmetric fill-reducing order, pivots on the diagonal
            lu = splu(K, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
            a = lu.solve(r[free])
            if target_volume is not None:
                b = lu.solve(g[free])
                dp = (g[free] @ a - c) / (g[free] @ b)
                dx = -a + b * dp
            else:
                dp, dx = 0.0, -a
            step = 1.0
            for _ in range(12):
                xt = x.reshape(-1).copy()
                xt[free] += step * dx
                xt = xt.reshape(x.shape)
                pt = pressure + step * dp
                tstate = self._residual(xt, pt, loads, tangent=False)
                if tstate is not None:
                    rt = tstate[0]
                    ct = self.cavity.value(xt) - target_volume if target_volume is not None else 0.0
                    scale = max(norm, force_tol)
                    if np.abs(rt[free]).max() <= 2.0 * scale or np.abs(rt[free]).max() <= force_tol \
                            or (target_volume is not None and abs(ct) < abs(c) and it == 1):
                        break
                step *= 0.5
            else:
                raise NoEquilibrium(f"Newton step {it}: no step length keeps the elements valid and the "
                                    f"residual bounded (|r| = {norm:.3g})")
            x, pressure = xt, pt
        raise NoEquilibrium(f"no convergence in {max_iterations} Newton iterations (|r| = {norm:.3g}, "
                            f"tolerance {force_tol:.3g})")

    # -- the equilibrium with the incompressibility enforced ----------------------------------

    def solve(self, x0, loads, *, target_volume: float | None = None, pressure: float = 0.0,
              force_tol: float, volume_tol: float, element_volume_tol: float = 1.0e-6,
              max_iterations: int = 40, max_uzawa: int = 30) -> Equilibrium:
        """Equilibrium from the start ``x0`` under ``loads`` (n_dofs).

        With ``target_volume`` the cavity keeps that volume and ``pressure`` is the first guess of its
        multiplier; without it the cavity pressure is prescribed. Tolerances: the largest free
        residual force, |V - V0|, and max |Jbar_e - 1|.
        """
        x = np.asarray(x0, dtype=float)
        multipliers_start = self.multipliers.copy()
        newton = 0
        try:
            for uzawa in range(1, max_uzawa + 1):
                x, pressure, its, norm = self._newton(x, pressure, loads, target_volume, force_tol, volume_tol,
                                                      max_iterations)
                newton += its
                err = self.solid.element_volume_ratio(x) - 1.0
                if np.abs(err).max() <= element_volume_tol:
                    break
                self.multipliers += self.kappa * err
            else:
                raise NoEquilibrium(f"element volumes not kept to {element_volume_tol:g} after {max_uzawa} "
                                    f"multiplier updates (max |Jbar - 1| = {np.abs(err).max():.3g})")
        except NoEquilibrium:
            self.multipliers = multipliers_start
            raise
        volume = self.cavity.value(x) if self.cavity is not None else float("nan")
        return Equilibrium(x=x, pressure=float(pressure), newton_iterations=newton, uzawa_iterations=uzawa,
                           volume=volume, max_element_volume_error=float(np.abs(err).max()), residual=float(norm),
                           multipliers=self.multipliers.copy())
