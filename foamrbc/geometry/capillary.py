"""Capillary radius profiles R(x): the wall of a straight axisymmetric capillary.

Every profile answers the same questions (SI metres throughout):

- ``radius(x)``: R at x, vectorised;
- ``min_radius(x0, x1)`` / ``max_radius(x0, x1)``: exact extremes on [x0, x1];
- ``varying_intervals(x0, x1)``: where R is not constant, so a mesher can put
  straight walls elsewhere and spend samples only where the wall bends;
- ``describe()``: one line for logs and reports.
"""

from __future__ import annotations

import csv
import math
from abc import ABC, abstractmethod
from importlib import resources
from pathlib import Path

import numpy as np

_UM = 1e-6


def _um(value: float) -> str:
    return f"{value / _UM:.6g}"


def _as_output(x, values):
    """Scalars in, float out; arrays in, arrays out."""
    return float(values) if np.ndim(x) == 0 else values


def _clip_intervals(intervals, x0, x1):
    out = []
    for a, b in intervals:
        a, b = max(a, x0), min(b, x1)
        if b <= a:
            continue
        if out and a <= out[-1][1]:
            out[-1] = (out[-1][0], float(max(out[-1][1], b)))
        else:
            out.append((float(a), float(b)))
    return out


class RadiusProfile(ABC):
    """The wall r = R(x) of a capillary."""

    @abstractmethod
    def radius(self, x):
        """R(x) in metres; accepts a scalar or an array."""

    @abstractmethod
    def _extreme_candidates(self, x0: float, x1: float) -> np.ndarray:
        """Points of [x0, x1] among which R takes its extremes on that interval."""

    @abstractmethod
    def varying_intervals(self, x0: float, x1: float) -> list[tuple[float, float]]:
        """Sorted disjoint sub-intervals of [x0, x1] outside which R is constant."""

    @abstractmethod
    def describe(self) -> str:
        """A short human-readable summary."""

    def min_radius(self, x0: float, x1: float) -> float:
        x0, x1 = _ordered(x0, x1)
        return float(np.min(self.radius(self._extreme_candidates(x0, x1))))

    def max_radius(self, x0: float, x1: float) -> float:
        x0, x1 = _ordered(x0, x1)
        return float(np.max(self.radius(self._extreme_candidates(x0, x1))))

    def __repr__(self) -> str:
        return f"<{type(self).__name__}: {self.describe()}>"


def _ordered(x0, x1):
    x0, x1 = float(x0), float(x1)
    if x1 < x0:
        raise ValueError(f"interval [{x0}, {x1}] is reversed")
    return x0, x1


def _require_positive(name: str, value: float) -> float:
    value = float(value)
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a finite length > 0 (metres), got {value!r}")
    return value


class ConstantProfile(RadiusProfile):
    """A straight tube."""

    def __init__(self, radius: float):
        self.constant_radius = _require_positive("radius", radius)

    def radius(self, x):
        return _as_output(x, np.full(np.shape(x), self.constant_radius))

    def _extreme_candidates(self, x0, x1):
        return np.array([x0])

    def varying_intervals(self, x0, x1):
        return []

    def describe(self):
        return f"constant radius {_um(self.constant_radius)} µm"


def smootherstep(t):
    """6t⁵ − 15t⁴ + 10t³ on [0, 1], clamped: C² joins to the flat parts, 1/2 at t = 1/2."""
    t = np.clip(t, 0.0, 1.0)
    return t * t * t * (t * (6.0 * t - 15.0) + 10.0)


class BottleneckProfile(RadiusProfile):
    """A tube of radius ``radius`` narrowed to ``throat_radius`` on a stretch.

    The throat starts at ``throat_start`` and is ``throat_length`` long, both
    measured at half-height of the C² transitions, each ``transition`` wide
    and centred on the two ends.  The seed's bottleneck is radius 4.5 µm,
    throat 3 µm over 0.5 mm of a 1.5 mm structure; its oxygen scenes are
    8.5 µm in diameter, narrowed over 1 mm of 2 mm to 6.5 or 7.5 µm.
    """

    def __init__(self, radius, throat_radius, throat_start, throat_length, transition):
        self.outer_radius = _require_positive("radius", radius)
        self.throat_radius = _require_positive("throat_radius", throat_radius)
        self.throat_start = float(throat_start)
        self.throat_length = _require_positive("throat_length", throat_length)
        self.transition = _require_positive("transition", transition)
        if not math.isfinite(self.throat_start):
            raise ValueError(f"throat_start must be finite, got {throat_start!r}")
        if self.transition > self.throat_length:
            # Overlapping transitions would never reach the throat radius.
            raise ValueError(
                f"transition ({_um(self.transition)} µm) must not exceed "
                f"throat_length ({_um(self.throat_length)} µm)"
            )

    @property
    def throat_end(self) -> float:
        return self.throat_start + self.throat_length

    def _transitions(self):
        half = 0.5 * self.transition
        return [
            (self.throat_start - half, self.throat_start + half),
            (self.throat_end - half, self.throat_end + half),
        ]

    def radius(self, x):
        xa = np.asarray(x, dtype=float)
        w = self.transition
        inside = smootherstep((xa - self.throat_start) / w + 0.5) - smootherstep(
            (xa - self.throat_end) / w + 0.5
        )
        return _as_output(x, self.outer_radius + (self.throat_radius - self.outer_radius) * inside)

    def _extreme_candidates(self, x0, x1):
        # R is monotone on each transition and flat elsewhere, so its extremes
        # on [x0, x1] are at the ends or at the ends of the flat throat.
        (_, a), (b, _) = self._transitions()
        return np.clip(np.array([x0, x1, a, b]), x0, x1)

    def varying_intervals(self, x0, x1):
        return _clip_intervals(self._transitions(), x0, x1)

    def describe(self):
        return (
            f"bottleneck radius {_um(self.outer_radius)} → {_um(self.throat_radius)} µm on "
            f"[{_um(self.throat_start)}, {_um(self.throat_end)}] µm "
            f"(C² transitions {_um(self.transition)} µm wide)"
        )


class EntranceProfile(RadiusProfile):
    """A straight tube of radius ``radius`` entered from a wider inlet of ``entrance_radius``.

    A red cell cannot be laid into a tube narrower than itself, so it starts in the
    inlet and enters the tube through one C² taper ``transition`` wide, centred on
    ``entrance_end`` (the half-height point), as cells enter the glass capillaries of
    the narrow-tube experiments from a wider channel (Hochmuth et al. 1970,
    Tomaiuolo et al. 2009).
    """

    def __init__(self, radius, entrance_radius, entrance_end, transition):
        self.tube_radius = _require_positive("radius", radius)
        self.entrance_radius = _require_positive("entrance_radius", entrance_radius)
        self.entrance_end = float(entrance_end)
        self.transition = _require_positive("transition", transition)
        if not math.isfinite(self.entrance_end):
            raise ValueError(f"entrance_end must be finite, got {entrance_end!r}")

    def _taper(self):
        half = 0.5 * self.transition
        return (self.entrance_end - half, self.entrance_end + half)

    def radius(self, x):
        xa = np.asarray(x, dtype=float)
        entered = smootherstep((xa - self.entrance_end) / self.transition + 0.5)
        return _as_output(x, self.entrance_radius + (self.tube_radius - self.entrance_radius) * entered)

    def _extreme_candidates(self, x0, x1):
        # monotone on the taper, flat on either side
        return np.clip(np.array([x0, x1, *self._taper()]), x0, x1)

    def varying_intervals(self, x0, x1):
        return _clip_intervals([self._taper()], x0, x1)

    def describe(self):
        return (
            f"tube radius {_um(self.tube_radius)} µm entered from a {_um(self.entrance_radius)} µm inlet "
            f"(C² taper {_um(self.transition)} µm wide, half height at {_um(self.entrance_end)} µm)"
        )


class TabulatedProfile(RadiusProfile):
    """R(x) from a table, by a monotone cubic (PCHIP) spline.

    PCHIP keeps the spline monotone between knots, so it never overshoots the
    table: the narrowest point of the capillary is a tabulated value.  Outside
    the table R is held at the end values.
    """

    def __init__(self, x, radius, source: str | None = None):
        from scipy.interpolate import PchipInterpolator

        where = f" in {source}" if source else ""
        x = np.asarray(x, dtype=float)
        radius = np.asarray(radius, dtype=float)
        if x.ndim != 1 or radius.shape != x.shape:
            raise ValueError(f"radius table{where}: x and radius must be 1-D arrays of one length")
        if x.size < 2:
            raise ValueError(f"radius table{where}: needs at least 2 rows, got {x.size}")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(radius))):
            raise ValueError(f"radius table{where}: contains a non-finite value")
        steps = np.diff(x)
        if np.any(steps <= 0):
            i = int(np.argmax(steps <= 0)) + 1
            raise ValueError(
                f"radius table{where}: x must be strictly increasing, but row {i + 1} has "
                f"x = {_um(x[i])} µm after x = {_um(x[i - 1])} µm"
            )
        if np.any(radius <= 0):
            i = int(np.argmax(radius <= 0))
            raise ValueError(
                f"radius table{where}: radius must be > 0 everywhere, but row {i + 1} "
                f"(x = {_um(x[i])} µm) has radius {_um(radius[i])} µm"
            )
        self.x = x
        self.table_radius = radius
        self.source = source
        self._spline = PchipInterpolator(x, radius, extrapolate=False)
        self._slope = self._spline.derivative()

    @classmethod
    def from_csv(cls, path) -> TabulatedProfile:
        """Read a CSV with header ``x_um,radius_um`` (micrometres)."""
        path = Path(path)
        with path.open(newline="") as stream:
            rows = list(csv.reader(stream))
        if not rows or [c.strip() for c in rows[0]] != ["x_um", "radius_um"]:
            found = ",".join(rows[0]) if rows else "(empty file)"
            raise ValueError(f"{path}: the first line must be 'x_um,radius_um', found {found!r}")
        xs, rs = [], []
        for line_number, row in enumerate(rows[1:], start=2):
            if not row or all(not c.strip() for c in row):
                continue
            if len(row) != 2:
                raise ValueError(f"{path}, line {line_number}: expected 2 values, got {len(row)}")
            try:
                xs.append(float(row[0]) * _UM)
                rs.append(float(row[1]) * _UM)
            except ValueError:
                raise ValueError(
                    f"{path}, line {line_number}: not a number in {','.join(row)!r}"
                ) from None
        return cls(xs, rs, source=path.name)

    def radius(self, x):
        xa = np.clip(np.asarray(x, dtype=float), self.x[0], self.x[-1])
        return _as_output(x, self._spline(xa))

    def _extreme_candidates(self, x0, x1):
        knots = self.x[(self.x > x0) & (self.x < x1)]
        return np.concatenate([[x0, x1], knots])

    def varying_intervals(self, x0, x1):
        # A knot interval is flat only if both end values agree and the spline
        # slope vanishes at both ends (then the Hermite cubic is constant).
        slope = self._slope(self.x)
        flat = (np.diff(self.table_radius) == 0) & (slope[:-1] == 0) & (slope[1:] == 0)
        intervals = [(self.x[i], self.x[i + 1]) for i in np.flatnonzero(~flat)]
        return _clip_intervals(intervals, x0, x1)

    def describe(self):
        name = self.source or "table"
        return (
            f"tabulated ({name}, {self.x.size} rows, PCHIP) radius "
            f"{_um(self.table_radius.min())}–{_um(self.table_radius.max())} µm on "
            f"[{_um(self.x[0])}, {_um(self.x[-1])}] µm"
        )


INVIVO_CSV = "invivo-8.5um.csv"


def invivo_profile() -> TabulatedProfile:
    """The in-vivo-like capillary of the seed's cell-shape study.

    Diameter 8.5 µm for x < 0 and x > 170 µm; in between a smooth rat-like
    variation (after Jeong et al. 2006; the seed's figure is not recoverable,
    so the curve is our choice) through a 6.5 µm minimum at x = 50 µm, a
    partial recovery to 7.5 µm at x = 85 µm and a 5.5 µm minimum at x = 120 µm.
    """
    with resources.as_file(resources.files("foamrbc.geometry") / "data" / INVIVO_CSV) as path:
        return TabulatedProfile.from_csv(path)
