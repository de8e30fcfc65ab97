"""NumPy/SciPy engine: mass-action right-hand side, analytic Jacobian, stiff solvers.

The network is built from the `Mechanism` reaction list, not written out by
hand, so it is the same 26 reactions Cantera and OpenFOAM get.  The state is
[O2, hemoglobin species...] in mol/m³ (tetramer concentrations).

Two modes:
  * closed volume: O2 is a state variable, consumed by binding and produced
    by release; total heme and total O2 (free + bound) are linear invariants,
    which BDF/Radau/LSODA preserve to round-off.
  * fixed PO2 (`fixed_o2_molm3` given): O2 is a boundary condition, held
    exactly; the state is the ten hemoglobin species and the system is linear,
    dh/dt = A h, so `linear_solution` (matrix exponential) is exact and
    serves as the reference for the solvers.

Every reaction has at most two reactants with unit order, so a rate is
k·c[a]·c[b] with b pointing to a constant 1 for unimolecular steps; the
Jacobian of a rate is then just k·c[b] on column a and k·c[a] on column b.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from .mechanism import Mechanism


class MassActionModel:
    def __init__(self, mech: Mechanism, fixed_o2_molm3: float | None = None):
        self.mech = mech
        self.fixed_o2_molm3 = None if fixed_o2_molm3 is None else float(fixed_o2_molm3)
        self.names = (mech.o2_name,) + tuple(s.name for s in mech.hemoglobin_species)
        index = {name: k for k, name in enumerate(self.names)}
        n, m = len(self.names), len(mech.reactions)
        one = n  # slot of the constant 1 appended to the concentrations
        self._a = np.empty(m, dtype=int)
        self._b = np.full(m, one, dtype=int)
        self.stoichiometry = np.zeros((n, m))
        for j, r in enumerate(mech.reactions):
            reactants = [index[s] for s in r.reactants]
            if len(reactants) > 2:
                raise ValueError(f"{r.equation}: more than two reactants")
            self._a[j] = reactants[0]
            if len(reactants) == 2:
                self._b[j] = reactants[1]
            for s in r.reactants:
                self.stoichiometry[index[s], j] -= 1
            for s in r.products:
                self.stoichiometry[index[s], j] += 1
        self.k = mech.rate_constants()
        self._m = m
        self._n = n
        self.bound_o2 = np.concatenate([[0.0], mech.bound_o2_per_tetramer])
        # state slice: everything, or the hemoglobin species only when O2 is held
        self._state = slice(0, n) if self.fixed_o2_molm3 is None else slice(1, n)
        if self.fixed_o2_molm3 is not None:
            self._A = self._jacobian_full(self._full(np.zeros(n - 1)))[1:, 1:]

    @property
    def closed(self) -> bool:
        return self.fixed_o2_molm3 is None

    @property
    def state_names(self) -> tuple[str, ...]:
        return self.names[self._state]

    # ---- concentrations ---------------------------------------------------
    def _full(self, y: np.ndarray) -> np.ndarray:
        if self.fixed_o2_molm3 is None:
            return np.concatenate([y, [1.0]])
        return np.concatenate([[self.fixed_o2_molm3], y, [1.0]])

    def state(self, o2_molm3: float, hemoglobin_molm3: np.ndarray) -> np.ndarray:
        h = np.asarray(hemoglobin_molm3, dtype=float)
        return np.concatenate([[o2_molm3], h]) if self.closed else h.copy()

    def split(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(O2, hemoglobin) from states of shape (n_state,) or (n_t, n_state)."""
        y = np.atleast_2d(y)
        if self.closed:
            return y[:, 0], y[:, 1:]
        return np.full(y.shape[0], self.fixed_o2_molm3), y

    # ---- right-hand side and Jacobian -------------------------------------
    def rates(self, y: np.ndarray) -> np.ndarray:
        c = self._full(y)
        return self.k * c[self._a] * c[self._b]

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        if not self.closed:
            return self._A @ y
        return self.stoichiometry @ self.rates(y)

    def _jacobian_full(self, c: np.ndarray) -> np.ndarray:
        drate = np.zeros((self._m, self._n + 1))
        rows = np.arange(self._m)
        np.add.at(drate, (rows, self._a), self.k * c[self._b])
        np.add.at(drate, (rows, self._b), self.k * c[self._a])
        return self.stoichiometry @ drate[:, : self._n]

    def jacobian(self, t: float, y: np.ndarray) -> np.ndarray:
        if not self.closed:
            return self._A
        return self._jacobian_full(self._full(y))

    # ---- observables ------------------------------------------------------
    def so2(self, y: np.ndarray) -> np.ndarray:
        _, h = self.split(y)
        return (h @ self.mech.bound_o2_per_tetramer) / (4.0 * h.sum(axis=1))

    def total_heme_molm3(self, y: np.ndarray) -> np.ndarray:
        _, h = self.split(y)
        return 4.0 * h.sum(axis=1)

    def total_o2_molm3(self, y: np.ndarray) -> np.ndarray:
        o2, h = self.split(y)
        return o2 + h @ self.mech.bound_o2_per_tetramer

    # ---- linear-algebra results for the fixed-PO2 mode --------------------
    def steady_state(self, tetramer_molm3: float) -> np.ndarray:
        """Fixed PO2: solve A h = 0 with Σh = total, by replacing one equation."""
        if self.closed:
            raise ValueError("steady_state is for the fixed-PO2 (linear) mode")
        M = self._A.copy()
        rhs = np.zeros(M.shape[0])
        M[0, :] = 1.0
        rhs[0] = tetramer_molm3
        return np.linalg.solve(M, rhs)

    def linear_solution(self, y0: np.ndarray, t_s: np.ndarray) -> np.ndarray:
        """Fixed PO2: exact h(t) = exp(A t) h0, one matrix exponential per time."""
        if self.closed:
            raise ValueError("linear_solution is for the fixed-PO2 (linear) mode")
        return np.array([expm(self._A * t) @ y0 for t in np.asarray(t_s, dtype=float)])

    def relaxation_time_s(self, y: np.ndarray) -> float:
        """Slowest time constant of the linearisation at y (zero modes = invariants dropped)."""
        lam = np.linalg.eigvals(self.jacobian(0.0, y))
        rate = np.abs(lam.real)
        rate = rate[rate > 1e-10 * rate.max()]
        return float(1.0 / rate.min())


@dataclass
class Trajectory:
    """Concentrations at the output times, plus a dense SO2(t) where available
    (`dense_so2` maps an array of times to an array of SO2)."""

    t_s: np.ndarray
    o2_molm3: np.ndarray
    hemoglobin_molm3: np.ndarray
    so2: np.ndarray
    engine: str
    method: str
    rtol: float
    atol: float
    dense_so2: Callable[[np.ndarray], np.ndarray] | None = field(default=None, repr=False)
    n_rhs: int = 0
    n_jacobian: int = 0
    n_lu: int = 0


SCIPY_METHODS = ("Radau", "BDF", "LSODA")


def integrate(
    model: MassActionModel,
    y0: np.ndarray,
    t_out_s: np.ndarray,
    method: str = "Radau",
    rtol: float = 1e-8,
    atol: float = 1e-12,
    analytic_jacobian: bool = True,
    t_end_s: float | None = None,
) -> Trajectory:
    """Integrate with `solve_ivp` from t = 0; values at `t_out_s` come from the solver's
    dense output, which is also kept for half-time searches up to `t_end_s`."""
    if method not in SCIPY_METHODS:
        raise ValueError(f"method must be one of {SCIPY_METHODS}, got {method!r}")
    t_out_s = np.asarray(t_out_s, dtype=float)
    t_end = float(max(t_out_s[-1], t_end_s or 0.0))
    sol = solve_ivp(
        model.rhs,
        (0.0, t_end),
        np.asarray(y0, dtype=float),
        method=method,
        rtol=rtol,
        atol=atol,
        jac=model.jacobian if analytic_jacobian else None,
        dense_output=True,
    )
    if not sol.success:
        raise RuntimeError(f"solve_ivp({method}) failed: {sol.message}")
    y = sol.sol(t_out_s).T
    y[t_out_s == 0.0] = y0  # the interpolant at the left end is exact anyway; keep it bit-exact
    o2, h = model.split(y)
    dense = sol.sol
    return Trajectory(
        t_s=t_out_s,
        o2_molm3=o2,
        hemoglobin_molm3=h,
        so2=model.so2(y),
        engine="scipy",
        method=method + ("" if analytic_jacobian else " (FD Jacobian)"),
        rtol=rtol,
        atol=atol,
        dense_so2=lambda t: model.so2(np.atleast_2d(dense(t).T)),
        n_rhs=sol.nfev,
        n_jacobian=sol.njev,
        n_lu=sol.nlu,
    )
