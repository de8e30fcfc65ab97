"""The case's mesh as it was at a written time (the times themselves: foamrbc.case.rbc_case).

rbcFoam moves the points and writes them to ``TIME/polyMesh/points``; the
topology stays in ``constant/polyMesh`` until a remesh writes a whole
``TIME/polyMesh``. A time directory being written, or cut by a kill, fails to
parse (OpenFOAM lists carry their length) and is treated as not there yet.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from ..mesh.measure import PolyMesh, read_points, read_polymesh


def mesh_at(case_dir: Path | str, time_dir: Path | None, constant: PolyMesh | None = None) -> PolyMesh:
    """The polyMesh at a written time: its own polyMesh if remeshed, else constant's with moved points.

    ``constant`` may pass an already read ``constant/polyMesh`` (reading faces is the slow part).
    Raises ValueError when the time's files are incomplete.
    """
    case_dir = Path(case_dir)
    own = time_dir / "polyMesh" if time_dir is not None else None
    if own is not None and (own / "faces").is_file():
        return read_polymesh(own)
    base = constant if constant is not None else read_polymesh(case_dir / "constant" / "polyMesh")
    if own is not None and (own / "points").is_file():
        points = read_points(own / "points")
        if points.shape != base.points.shape:
            raise ValueError(f"{own / 'points'}: {len(points)} points, the mesh has {len(base.points)}")
        return replace(base, points=points)
    return base


def front_faces(mesh: PolyMesh) -> tuple[np.ndarray, list[np.ndarray]]:
    """Owner cell and point labels of each face of the ``front`` wedge patch (one per cell)."""
    patch = mesh.patches.get("front")
    if patch is None:
        wedges = [p for p in mesh.patches.values() if p["type"] == "wedge"]
        if not wedges:
            raise ValueError("the mesh has no front/wedge patch: not an axisymmetric case")
        patch = wedges[0]
    starts = np.concatenate([[0], np.cumsum(mesh.face_sizes)])
    faces = range(patch["startFace"], patch["startFace"] + patch["nFaces"])
    labels = [mesh.face_points[starts[f] : starts[f + 1]] for f in faces]
    return mesh.owner[patch["startFace"] : patch["startFace"] + patch["nFaces"]], labels


def meridian_coordinates(points: np.ndarray) -> np.ndarray:
    """(x, r) of points, r = sqrt(y² + z²): the meridian plane of the wedge."""
    return np.column_stack([points[:, 0], np.hypot(points[:, 1], points[:, 2])])
