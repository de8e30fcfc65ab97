"""A red cell's cytosol meshed afresh inside its membrane, the rest of the meridian mesh kept.

The cytosol's quads are laid out across the resting disc; stretched x3 into a bullet at a
constriction's entrance they shear past the quality limit, whatever the smoothing
(docs/decisions/mesh-motion.md). The standard ALE cannot remesh its frame, but the cytosol is
closed by the membrane: meshing it again, with the membrane's inner surface nodes as its
boundary, changes no cell outside it, so the plasma's mesh keeps its whole history.
"""

from __future__ import annotations

import numpy as np

from .meridian import (
    MeridianMesh,
    _GMSH_FALLBACKS,
    _GMSH_OPTIONS,
    _InvertedElements,
    _classify_boundary,
    _counter_clockwise,
    _gmsh_model,
    _surface_faces,
    graded_size_field,
)


def mesh_inside(inner: np.ndarray, size: float, verbose: bool = False) -> tuple[np.ndarray, np.ndarray, list]:
    """Quads (and a few triangles) filling the region between the polyline ``inner`` ((n, 2) meridian
    points from one axis end to the other, both ends at r = 0) and the axis.

    Every point of ``inner`` is a node, and no other node lies on it, so the mesh conforms to the
    membrane band attached to those points. The size grows from the membrane's segment length by
    ``SIZE_GRADING`` per cell width up to ``size``, as a fresh mesh's cytosol. Returns the nodes
    ((m, 2), ``inner``'s first), the index of each of ``inner``'s points among them, and the faces
    (counter-clockwise index arrays)."""
    inner = np.asarray(inner, dtype=float)
    if inner.ndim != 2 or inner.shape[1] != 2 or len(inner) < 3:
        raise ValueError(f"the inner surface must be (n >= 3, 2) meridian points, got shape {inner.shape}")
    if inner[0, 1] != 0.0 or inner[-1, 1] != 0.0:
        raise ValueError("the inner surface must start and end on the axis (r = 0)")
    spacing = float(np.linalg.norm(np.diff(inner, axis=0), axis=1).mean())
    failures = []
    for fallback in ({}, *_GMSH_FALLBACKS):
        try:
            return _mesh_inside(inner, min(spacing, size), size, verbose, {**_GMSH_OPTIONS, **fallback})
        except _InvertedElements as error:
            failures.append(f"gmsh algorithm {({**_GMSH_OPTIONS, **fallback})['Mesh.Algorithm']}: {error}")
    raise RuntimeError("gmsh could not mesh the cytosol without turning elements over: " + "; ".join(failures))


def _mesh_inside(inner, spacing, size, verbose, options):
    with _gmsh_model(verbose, options) as gmsh:
        geo = gmsh.model.geo
        tags = [geo.addPoint(float(x), float(r), 0.0) for x, r in inner]
        # one straight edge per membrane segment, meshed with its two end nodes only
        curves = [geo.addLine(a, b) for a, b in zip(tags[:-1], tags[1:])]
        for tag in curves:
            geo.mesh.setTransfiniteCurve(tag, 2)
        axis = geo.addLine(tags[-1], tags[0])
        surface = geo.addPlaneSurface([geo.addCurveLoop(curves + [axis])])
        geo.mesh.setRecombine(2, surface)
        geo.synchronize()
        gmsh.model.mesh.field.setAsBackgroundMesh(graded_size_field(gmsh, curves, spacing, size))
        gmsh.option.setNumber("Mesh.MeshSizeMax", size)
        try:
            gmsh.model.mesh.generate(2)
        except Exception as error:
            raise RuntimeError(f"gmsh could not mesh the cytosol: {error}") from error
        mesh = gmsh.model.mesh
        node_tags, coords, _ = mesh.getNodes()
        points = coords.reshape(-1, 3)[:, :2].copy()
        index_of = np.full(int(node_tags.max()) + 1, -1, dtype=np.int64)
        index_of[node_tags.astype(np.int64)] = np.arange(len(node_tags))
        on_axis, _, _ = mesh.getNodes(1, axis, includeBoundary=True)
        points[index_of[on_axis.astype(np.int64)], 1] = 0.0
        corners = np.array([index_of[int(mesh.getNodes(0, t)[0][0])] for t in tags])
        points[corners] = inner  # exactly the membrane's nodes
        faces = _surface_faces(mesh, surface, index_of, points, "cytosol")
    return points, corners, faces


def replace_cytosol(mesh: MeridianMesh, zone: str, inner_nodes: np.ndarray, size: float,
                    x_min: float, x_max: float) -> MeridianMesh:
    """``mesh`` with the faces of ``zone`` replaced by a fresh mesh of the region inside the polyline
    of its nodes ``inner_nodes`` (the membrane's inner surface, axis to axis). The other faces and
    their nodes are kept exactly."""
    keep = [i for i, z in enumerate(mesh.zone) if z != zone]
    if len(keep) == len(mesh.zone):
        raise ValueError(f"the mesh has no zone {zone}")
    points, corners, faces = mesh_inside(mesh.points[inner_nodes], size)
    # the old nodes used by kept faces stay, numbered as before; the new interior nodes follow
    used = np.zeros(len(mesh.points), bool)
    for i in keep:
        used[mesh.faces[i]] = True
    renumber = np.cumsum(used) - 1
    kept_points = mesh.points[used]
    index = np.full(len(points), -1, dtype=np.int64)
    index[corners] = renumber[inner_nodes]
    fresh = np.flatnonzero(index < 0)
    index[fresh] = len(kept_points) + np.arange(fresh.size)
    all_points = np.vstack([kept_points, points[fresh]])
    all_faces = [renumber[mesh.faces[i]] for i in keep] + [index[f] for f in faces]
    zones = [mesh.zone[i] for i in keep] + [zone] * len(faces)
    all_faces = _counter_clockwise(all_points, all_faces)
    return MeridianMesh(points=all_points, faces=all_faces, zone=zones,
                        boundary=_classify_boundary(all_points, all_faces, x_min, x_max), info=dict(mesh.info))
