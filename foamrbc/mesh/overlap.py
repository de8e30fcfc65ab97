"""Volumes shared by the cells of two wedge meshes of the same region (conservative remapping).

A wedge cell is the prism {(x, y, z): (x, y) in P, |z| <= y tan(θ/2)} over its meridian polygon P
(see :mod:`foamrbc.mesh.polymesh`), so its volume is 2 tan(θ/2) ∫_P y dA: proportional to the
first moment of P about the axis. The volume two cells share is then, up to the same factor, the
first moment of the intersection of their meridian polygons. Each polygon is split into triangles
and each pair of triangles that may touch is intersected by clipping one with the other's three
edges (Sutherland–Hodgman, exact for a convex clip), vectorised over the pairs.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix, csr_matrix
from scipy.spatial import cKDTree

from .measure import PolyMesh


def meridian_polygons(mesh: PolyMesh, points: np.ndarray) -> list[np.ndarray]:
    """Each cell's meridian polygon as (n, 2) (x, r) counter-clockwise: its face on the ``front``
    wedge patch, r = sqrt(y² + z²)."""
    front = mesh.patches["front"]
    offsets = np.concatenate([[0], np.cumsum(mesh.face_sizes)])
    polygons: list[np.ndarray | None] = [None] * mesh.n_cells
    for face in range(front["startFace"], front["startFace"] + front["nFaces"]):
        p = points[mesh.face_points[offsets[face]:offsets[face + 1]]]
        xr = np.column_stack([p[:, 0], np.hypot(p[:, 1], p[:, 2])])
        polygons[mesh.owner[face]] = xr if _signed_area(xr) > 0 else xr[::-1]
    missing = [c for c, poly in enumerate(polygons) if poly is None]
    if missing:
        raise ValueError(f"cells {missing[:5]} have no face on the front wedge patch: not a wedge mesh")
    return polygons


def _signed_area(p: np.ndarray) -> float:
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _triangles(polygons: list[np.ndarray], skip_folded: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Counter-clockwise triangles (T, 3, 2) covering the polygons, and the polygon of each: a fan
    from the first vertex whose fan triangles all have positive area (any vertex of a convex
    polygon, the reflex vertex of a non-convex quad). A folded polygon (no such vertex) is an
    error, or with ``skip_folded`` left out: it covers nothing."""
    tris, owner = [], []
    for cell, poly in enumerate(polygons):
        n = len(poly)
        for start in range(n):
            p = np.roll(poly, -start, axis=0)
            fan = np.stack([np.broadcast_to(p[0], (n - 2, 2)), p[1:-1], p[2:]], axis=1)
            if all(_signed_area(t) > 0 for t in fan):
                break
        else:
            if skip_folded:
                continue
            raise ValueError(f"cell {cell}'s meridian polygon {poly.tolist()} cannot be fanned into triangles")
        tris.append(fan)
        owner += [cell] * (n - 2)
    return np.concatenate(tris), np.array(owner)


def _clip(subject: np.ndarray, count: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each polygon subject[k, :count[k]] clipped to the left of the directed line a[k] -> b[k]."""
    m = subject.shape[1]
    idx = np.arange(m)
    nxt = np.where(idx[None, :] + 1 < count[:, None], idx[None, :] + 1, 0)
    q = np.take_along_axis(subject, nxt[..., None], axis=1)
    e = (b - a)[:, None, :]
    side_p = e[..., 0] * (subject[..., 1] - a[:, None, 1]) - e[..., 1] * (subject[..., 0] - a[:, None, 0])
    side_q = np.take_along_axis(side_p, nxt, axis=1)
    valid = idx[None, :] < count[:, None]
    keep = valid & (side_p >= 0)
    cross = valid & ((side_p >= 0) != (side_q >= 0))
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(cross, side_p / (side_p - side_q), 0.0)
    crossing = subject + t[..., None] * (q - subject)
    # interleave: vertex i (if inside), then the crossing of edge i (if any), and compact
    pts = np.stack([subject, crossing], axis=2).reshape(len(subject), 2 * m, 2)
    mask = np.stack([keep, cross], axis=2).reshape(len(subject), 2 * m)
    order = np.argsort(~mask, axis=1, kind="stable")
    new_count = mask.sum(1)
    width = max(int(new_count.max(initial=0)), 1)
    return np.take_along_axis(pts, order[:, :width, None], axis=1), new_count


def first_moment(polygon: np.ndarray) -> float:
    """∫ r dA of a counter-clockwise polygon (n, 2) in (x, r)."""
    return float(_first_moments(polygon[None] - [polygon[0, 0], 0.0], np.array([len(polygon)]))[0])


def _first_moments(poly: np.ndarray, count: np.ndarray) -> np.ndarray:
    """∫ r dA of each counter-clockwise polygon poly[k, :count[k]] in (x, r)."""
    m = poly.shape[1]
    idx = np.arange(m)
    nxt = np.where(idx[None, :] + 1 < count[:, None], idx[None, :] + 1, 0)
    q = np.take_along_axis(poly, nxt[..., None], axis=1)
    term = (poly[..., 0] * q[..., 1] - q[..., 0] * poly[..., 1]) * (poly[..., 1] + q[..., 1]) / 6.0
    return np.where(idx[None, :] < count[:, None], term, 0.0).sum(1) * (count >= 3)


def triangle_overlap_moments(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """First moment about the axis (∫ r dA) of the intersection of triangles a[k] and b[k], both
    (N, 3, 2) counter-clockwise in (x, r)."""
    # x relative to each pair's own origin: lab x (mm) against cell sizes (0.1 um) would cost
    # four digits in the cross products; r stays absolute, the moment is about the axis
    shift = np.column_stack([b[:, 0, 0], np.zeros(len(b))])[:, None, :]
    poly, count = a - shift, np.full(len(a), 3)
    clip = b - shift
    for i in range(3):
        poly, count = _clip(poly, count, clip[:, i], clip[:, (i + 1) % 3])
    return _first_moments(poly, count)


def shared_moments(old: list[np.ndarray], new: list[np.ndarray], old_zone: np.ndarray,
                   new_zone: np.ndarray) -> csr_matrix:
    """(new cells x old cells) first moments ∫ r dA of the intersections of their meridian
    polygons, for cells of the same zone only (no species crosses a zone in a remap). Folded old
    cells (a remesh is often asked for because one folded) share nothing: the new cells over them
    take the means of the old cells they do overlap, and the per-zone correction keeps the content."""
    tri_old, of_old = _triangles(old, skip_folded=True)
    tri_new, of_new = _triangles(new)
    reach_old = np.linalg.norm(tri_old - tri_old.mean(1, keepdims=True), axis=2).max(1)
    reach_new = np.linalg.norm(tri_new - tri_new.mean(1, keepdims=True), axis=2).max(1)
    near = cKDTree(tri_old.mean(1)).query_ball_point(tri_new.mean(1), reach_new + reach_old.max())
    j = np.repeat(np.arange(len(tri_new)), [len(n) for n in near])
    i = np.concatenate([np.asarray(n, dtype=np.int64) for n in near]) if len(j) else np.zeros(0, np.int64)
    lo_o, hi_o, lo_n, hi_n = tri_old.min(1), tri_old.max(1), tri_new.min(1), tri_new.max(1)
    touch = (np.all(lo_o[i] <= hi_n[j], axis=1) & np.all(lo_n[j] <= hi_o[i], axis=1)
             & (old_zone[of_old[i]] == new_zone[of_new[j]]))
    i, j = i[touch], j[touch]
    moments = triangle_overlap_moments(tri_new[j], tri_old[i])
    return coo_matrix((moments, (of_new[j], of_old[i])), shape=(len(new), len(old))).tocsr()
