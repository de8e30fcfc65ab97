"""Resting red blood cell shapes: the Evans–Fung biconcave disc.

The outer membrane surface is

    z(r) = ±(D/4) √(1−ρ²) (c0 + c1 ρ² + c2 ρ⁴),   ρ = 2r/D,

with the disc axis along the capillary axis x.  In the meridian half-plane
(x, r ≥ 0) a cell centred at x_c occupies |x − x_c| ≤ z(r), 0 ≤ r ≤ D/2.
The membrane is a solid layer of thickness h0 whose outer surface is the
profile above; its inner surface is the outer one offset by h0 along the
inward normal.

Everything is parametrised by the meridian angle φ ∈ [0, π] with

    r(φ) = (D/2) sin φ,   x(φ) − x_c = (D/4) cos φ · P(sin²φ),

which runs from the front axis point (φ = 0, x = x_c + z(0)) over the rim
(φ = π/2) to the back axis point (φ = π).  Because √(1−ρ²) = |cos φ| the
rim, where dz/dr → ∞, is an ordinary smooth point of this curve, so Gauss
quadrature in φ converges spectrally for volume and area.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

# Enough Gauss points that volume and area are exact to round-off for any
# smooth shape of this family (the integrands are trigonometric polynomials
# of modest degree for the outer surface; the offset surface is analytic).
_QUADRATURE_POINTS = 256
# Dense table used to place contour points by arc length and to validate
# the inner (offset) surface.
_TABLE_POINTS = 4097


@dataclass(frozen=True)
class RBCShape:
    """An axisymmetric biconcave cell of the Evans–Fung family (SI metres)."""

    name: str
    diameter: float
    c0: float
    c1: float
    c2: float
    membrane_thickness: float = 200e-9

    def __post_init__(self):
        if not self.diameter > 0:
            raise ValueError(f"RBC '{self.name}': diameter must be > 0, got {self.diameter!r}")
        if not self.membrane_thickness > 0:
            raise ValueError(
                f"RBC '{self.name}': membrane_thickness must be > 0, got {self.membrane_thickness!r}"
            )
        rho2 = np.linspace(0.0, 1.0, 1001)
        if np.any(self._polynomial(rho2) <= 0):
            raise ValueError(
                f"RBC '{self.name}': c0 + c1 ρ² + c2 ρ⁴ must stay > 0 on 0 ≤ ρ ≤ 1 "
                f"(c0={self.c0}, c1={self.c1}, c2={self.c2}), or the two faces cross"
            )
        self._check_inner_surface()

    # -- the shape function ----------------------------------------------------

    @property
    def radius(self) -> float:
        return 0.5 * self.diameter

    def _polynomial(self, u):
        """P(u) = c0 + c1 u + c2 u² with u = ρ²."""
        return self.c0 + (self.c1 + self.c2 * u) * u

    def _polynomial_slope(self, u):
        return self.c1 + 2.0 * self.c2 * u

    def half_thickness(self, r):
        """z(r): half the axial thickness of the cell at radius r (0 outside D/2)."""
        rho2 = np.clip((2.0 * np.asarray(r, dtype=float) / self.diameter) ** 2, 0.0, 1.0)
        return 0.25 * self.diameter * np.sqrt(1.0 - rho2) * self._polynomial(rho2)

    def _outer(self, phi):
        """Outer meridian curve and its first two φ-derivatives (centre at x = 0)."""
        s, c = np.sin(phi), np.cos(phi)
        u = s * s
        quarter, half = 0.25 * self.diameter, 0.5 * self.diameter
        p, dp, ddp = self._polynomial(u), self._polynomial_slope(u), 2.0 * self.c2
        x = quarter * c * p
        r = half * s
        dx = quarter * (-s * p + 2.0 * s * c * c * dp)
        dr = half * c
        ddx = quarter * (-c * p + dp * (2.0 * c**3 - 6.0 * u * c) + 4.0 * u * c**3 * ddp)
        ddr = -half * s
        return x, r, dx, dr, ddx, ddr

    def _inner(self, phi):
        """Inner surface: the outer one offset by h0 along the inward normal.

        With the curve traversed front → rim → back the cell lies on its left,
        so the inward normal is the tangent turned by +90°: (−r', x')/|c'|.
        """
        x, r, dx, dr, ddx, ddr = self._outer(phi)
        h = self.membrane_thickness
        speed = np.hypot(dx, dr)
        nx, nr = -dr / speed, dx / speed
        # d(normal)/dφ = J (c''/|c'| − c' (c'·c'')/|c'|³), J = rotation by +90°
        proj = (dx * ddx + dr * ddr) / speed**3
        tx, tr = ddx / speed - dx * proj, ddr / speed - dr * proj
        return x + h * nx, r + h * nr, dx - h * tr, dr + h * tx

    # -- contours for meshing ------------------------------------------------

    def _arc_length_angles(self, n: int) -> np.ndarray:
        """n meridian angles spaced uniformly in outer arc length, ends exact."""
        if n < 3:
            raise ValueError(f"a contour needs at least 3 points, got n={n}")
        phi = np.linspace(0.0, math.pi, _TABLE_POINTS)
        _, _, dx, dr, _, _ = self._outer(phi)
        speed = np.hypot(dx, dr)
        arc = np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(phi))])
        targets = np.linspace(0.0, arc[-1], n)
        angles = np.interp(targets, arc, phi)
        angles[0], angles[-1] = 0.0, math.pi
        return angles

    def outer_contour(self, n: int = 201, x_center: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """(x, r) of n points on the outer meridian curve, front axis → rim → back axis.

        Points are uniform in arc length and lie exactly on the curve; the two
        axis points have r = 0 exactly.
        """
        x, r, *_ = self._outer(self._arc_length_angles(n))
        r[0] = r[-1] = 0.0
        return x + x_center, r

    def inner_contour(self, n: int = 201, x_center: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """(x, r) of the inner membrane surface, point i paired with outer point i.

        Point i is outer point i moved h0 along the inward normal, so the pair
        spans the membrane straight across: meshing the membrane as quads
        between paired points gives near-rectangular cells.
        """
        x, r, *_ = self._inner(self._arc_length_angles(n))
        r[0] = r[-1] = 0.0
        return x + x_center, r

    # -- integral properties -------------------------------------------------

    @staticmethod
    def _gauss(n=_QUADRATURE_POINTS):
        nodes, weights = np.polynomial.legendre.leggauss(n)
        return 0.5 * math.pi * (nodes + 1.0), 0.5 * math.pi * weights

    @staticmethod
    def _revolved_volume(r, dx, weights):
        # Divergence theorem on the solid of revolution: V = −π ∮ r² dx, the
        # curve running front (large x) to back; the axis closes it at r = 0.
        return -math.pi * np.sum(weights * r * r * dx)

    def volume(self) -> float:
        """Volume enclosed by the outer membrane surface (m³)."""
        phi, w = self._gauss()
        _, r, dx, *_ = self._outer(phi)
        return float(self._revolved_volume(r, dx, w))

    def area(self) -> float:
        """Area of the outer membrane surface (m²)."""
        phi, w = self._gauss()
        _, r, dx, dr, _, _ = self._outer(phi)
        return float(2.0 * math.pi * np.sum(w * r * np.hypot(dx, dr)))

    def cytosol_volume(self) -> float:
        """Volume enclosed by the inner membrane surface (m³)."""
        phi, w = self._gauss()
        _, r, dx, _ = self._inner(phi)
        return float(self._revolved_volume(r, dx, w))

    def membrane_volume(self) -> float:
        return self.volume() - self.cytosol_volume()

    def thickness_max(self) -> float:
        """Largest axial thickness 2 max z(r) (m)."""
        from scipy.optimize import minimize_scalar

        rho = np.linspace(0.0, 1.0, 2001)
        z = self.half_thickness(rho * self.radius)
        i = int(np.argmax(z))
        lo, hi = rho[max(i - 1, 0)], rho[min(i + 1, rho.size - 1)]
        best = minimize_scalar(
            lambda q: -self.half_thickness(q * self.radius), bounds=(lo, hi), method="bounded",
            options={"xatol": 1e-12},
        )
        return float(2.0 * max(-best.fun, z[i]))

    def thickness_centre(self) -> float:
        return float(2.0 * self.half_thickness(0.0))

    def rest_aspect_ratio(self) -> float:
        """L/D at rest: largest axial thickness over diameter (the seed's 2.4/7.34 ≈ 0.33)."""
        return self.thickness_max() / self.diameter

    def scaled_to_radius(self, radius: float) -> RBCShape:
        """The same shape scaled uniformly; the membrane keeps its thickness."""
        if not radius > 0:
            raise ValueError(f"RBC radius must be > 0, got {radius!r}")
        return replace(self, diameter=2.0 * radius)

    # -- validation ----------------------------------------------------------

    def _check_inner_surface(self):
        """The offset surface must be a simple curve strictly inside the cell.

        It cusps where the outer curve is convex with a radius of curvature
        below h0 (1 − h0 κ ≤ 0), and the two faces of the inner surface touch
        where the cell is thinner than 2 h0.
        """
        h = self.membrane_thickness
        phi = np.linspace(0.0, math.pi, 2001)
        _, _, dx, dr, ddx, ddr = self._outer(phi)
        curvature = (dx * ddr - dr * ddx) / np.hypot(dx, dr) ** 3
        if np.any(1.0 - h * curvature <= 0.05):
            worst = float(1.0 / curvature.max())
            raise ValueError(
                f"RBC '{self.name}': the membrane ({h * 1e9:.0f} nm) is too thick for the "
                f"sharpest bend of the outer surface (radius of curvature {worst * 1e9:.0f} nm)"
            )
        centre = 2.0 * float(self.half_thickness(0.0))
        if centre <= 2.0 * h:
            raise ValueError(
                f"RBC '{self.name}': the cell is {centre * 1e9:.0f} nm thick at the centre, "
                f"less than two membranes ({2 * h * 1e9:.0f} nm): no room for cytosol"
            )
        x, r = self.inner_contour(401)
        if np.any(r[1:-1] <= 0.0):
            raise ValueError(f"RBC '{self.name}': the inner membrane surface crosses the axis")
        if polyline_self_intersects(x, r):
            raise ValueError(f"RBC '{self.name}': the inner membrane surface intersects itself")


def polyline_self_intersects(x: np.ndarray, y: np.ndarray) -> bool:
    """Whether an open polyline crosses itself (neighbouring segments excluded)."""
    p = np.column_stack([x, y])
    a, b = p[:-1], p[1:]
    n = len(a)
    i, j = np.triu_indices(n, k=2)
    a1, b1, a2, b2 = a[i], b[i], a[j], b[j]

    def orient(p, q, r):
        return (q[:, 0] - p[:, 0]) * (r[:, 1] - p[:, 1]) - (q[:, 1] - p[:, 1]) * (r[:, 0] - p[:, 0])

    d1, d2 = orient(a1, b1, a2), orient(a1, b1, b2)
    d3, d4 = orient(a2, b2, a1), orient(a2, b2, b1)
    crossing = (d1 * d2 < 0) & (d3 * d4 < 0)
    return bool(np.any(crossing))


# Shape parameters.  Each diameter and coefficient set gives the outer surface.
_SHAPES = {
    # Seed paper's cell, after Weibel, "The Pathway for Oxygen" (1984):
    # D = 7.34 µm, 1.4 µm thick at the centre, 2.4 µm at the thickest (at
    # ρ = 0.70, where Evans–Fung have it); coefficients fitted to those three
    # numbers in the Evans–Fung form → V ≈ 83.3 µm³, A ≈ 118.1 µm².
    "seed": dict(diameter=7.34e-6, c0=0.38147, c1=1.28282, c2=-0.39292),
    # Evans & Fung, Microvasc. Res. 4 (1972) 335: mean human RBC,
    # D0 = 7.82 µm → V ≈ 94.1 µm³, A ≈ 134.1 µm², thickness 0.81 / 2.57 µm.
    "evans-fung": dict(diameter=7.82e-6, c0=0.207161, c1=2.002558, c2=-1.122762),
}


def rbc_shape(name: str, radius: float | None = None, membrane_thickness: float = 200e-9) -> RBCShape:
    """A named resting cell, optionally scaled uniformly to a given rim radius.

    ``membrane_thickness`` defaults to the seed's 200 nm.
    """
    try:
        params = _SHAPES[name]
    except KeyError:
        raise ValueError(f"unknown RBC shape {name!r}; known: {', '.join(sorted(_SHAPES))}") from None
    shape = RBCShape(name=name, membrane_thickness=membrane_thickness, **params)
    if radius is not None:
        shape = shape.scaled_to_radius(radius)
    return shape


def shape_names() -> list[str]:
    return sorted(_SHAPES)
