"""The outer membrane contour of each red cell in the meridian plane, from a (moved) polyMesh.

The outer surface of cell k is the set of internal faces between ``membrane_k``
and ``plasma`` cells. In the wedge each such face spans the front and back
planes; its points on the front plane (and on the axis, where the wedge has no
duplicated points) are the two ends of one edge of the contour in (x, r).
Chaining those edges by point label (no coordinate rounding) gives the profile
as an ordered polyline from the axis at the cell's rear, round the rim, to the
axis at its front.
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np

from ..mesh.measure import PolyMesh, outer_membrane_faces
from .case_mesh import meridian_coordinates


def _chain(edges: list[tuple[int, int]], xr: np.ndarray) -> list[int]:
    """Point labels in order along the polyline made of ``edges`` (one connected chain)."""
    adjacent: dict[int, list[int]] = defaultdict(list)
    for a, b in edges:
        adjacent[a].append(b)
        adjacent[b].append(a)
    ends = [p for p, nb in adjacent.items() if len(nb) == 1]
    # Start at the upstream end (smaller x) so every profile runs rear -> front;
    # a closed contour (a cell off the axis) starts at its most upstream point
    candidates = ends if ends else list(adjacent)
    start = min(candidates, key=lambda p: (xr[p, 0], xr[p, 1]))
    order, previous, current = [start], -1, start
    while True:
        nxt = [p for p in adjacent[current] if p != previous]
        if not nxt or nxt[0] == start:
            break
        previous, current = current, nxt[0]
        order.append(current)
        if len(order) > len(adjacent):
            raise ValueError("membrane contour is not a simple chain")
    if len(order) != len(adjacent):
        raise ValueError(f"membrane contour has {len(adjacent) - len(order)} points off the main chain")
    return order


def outer_membrane_profile(mesh: PolyMesh, k: int) -> np.ndarray:
    """Outer contour of cell k as an (M, 2) array of (x, r) [m], rear axis point to front axis point."""
    faces = outer_membrane_faces(mesh, k)
    if faces.size == 0:
        raise ValueError(f"cell {k}: no faces between membrane_{k} and plasma")
    points = mesh.points
    # Front-plane and axis points have z >= 0; back-plane points have z < 0 by
    # r tan(wedge/2), far more than the round-off allowed here
    tolerance = 1e-9 * float(np.abs(points).max())
    starts = np.concatenate([[0], np.cumsum(mesh.face_sizes)])
    xr = meridian_coordinates(points)
    edges = []
    for f in faces:
        labels = mesh.face_points[starts[f] : starts[f + 1]]
        front = [int(p) for p in labels if points[p, 2] >= -tolerance]
        if len(front) != 2:
            raise ValueError(f"cell {k}: interface face {f} has {len(front)} front points, expected 2")
        edges.append((front[0], front[1]))
    order = _chain(edges, xr)
    return xr[order]


def outer_membrane_profiles(mesh: PolyMesh) -> list[np.ndarray]:
    """Outer contours of all red cells of the mesh, cell 0 first."""
    n = 0
    while f"membrane_{n}" in mesh.cell_zones:
        n += 1
    return [outer_membrane_profile(mesh, k) for k in range(n)]
