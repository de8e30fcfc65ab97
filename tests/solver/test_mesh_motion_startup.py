"""The fluid mesh through a red cell's start-up, where the old mesh motion folded, and the remesh
where its shape has settled.

capillary-1's seed cell turns from its biconcave rest shape into a parachute in its first ~50 ms.
With the displacement Laplacian's non-orthogonal correction lagged from step to step and its
diffusivity taken on the current mesh, the fluid mesh alternated between two states once its worst
faces reached ~60 degrees (non-orthogonality +5, -4, +6, -5 degrees on consecutive steps from
13 ms on) and folded at 20.7 ms (66 -> 78 degrees in one step): the run remeshed there
(docs/decisions/mesh-motion.md). The motion now converges the correction within the step on a
diffusivity from the reference mesh. The start-up then wears the mesh to ~61 degrees without
folding, and where the shape has settled (the flow would freeze) the run remeshes once, on purpose:
a worn mesh biases the settled L/D by up to 3.5 %.
"""

from __future__ import annotations

import csv
import shutil

import numpy as np
import pytest

from foamrbc.case import make_case
from foamrbc.case.rbc_case import RbcCase
from foamrbc.cli import main as cli
from foamrbc.foam import build
from foamrbc.mesh.measure import PolyMesh, read_points, read_polymesh
from foamrbc.run.remesh import remesh
from foamrbc.scene import load_scene, resolve

pytestmark = [pytest.mark.openfoam, pytest.mark.build,
              pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")]

#: Past the settled-shape remesh (measured at 0.123 s) and the first frozen step on the fresh
#: mesh (0.204 s)
END_S = 0.21
#: The old motion folded at 20.7 ms (with steps of at most 0.25 ms at 25.7 ms); the new one wears
#: smoothly through the start-up
START_UP_S = 0.03


def test_the_start_up_does_not_fold_the_mesh_and_the_settled_shape_gets_a_fresh_one(tmp_path):
    build(progress=lambda *_: None)
    raw = load_scene("capillary-1")
    base_dir = raw.pop("_base_dir", None)
    # the default motion (smoothing of the total displacement, no ring, no relaxation, the settled
    # remesh on), not the scene's own
    raw.pop("mesh", None)
    raw.pop("quality", None)
    raw["time"].update({"end_s": END_S, "write_interval_s": END_S})
    scene = resolve(raw, base_dir=base_dir)
    margin = scene["quality"]["remesh_settled_above_deg"]
    case = tmp_path / "start-up"
    make_case(scene, case, progress=lambda *_: None)
    assert cli(["run", str(case)]) == 0

    with open(case / "postProcessing" / "rbcFoam" / "remeshes.csv") as f:
        remeshes = list(csv.DictReader(f))
    # one remesh, not on the mesh limits but where the shape settled, after the start-up
    assert len(remeshes) == 1
    assert "settled on a worn mesh" in remeshes[0]["reason"]
    remeshed_at = float(remeshes[0]["time_s"])
    assert remeshed_at > START_UP_S

    rows = RbcCase(case).steps()
    time = np.array([r["time_s"] for r in rows])
    angle = np.array([r["max_non_orthogonality_deg"] for r in rows])
    limit = scene["quality"]["max_non_orthogonality_deg"]
    before = time <= remeshed_at
    assert angle[before].max() < limit - 5
    # no step-to-step alternation: after the first 5 ms (the fastest change of shape, up to
    # +1.7 degrees per step) the worst face wears smoothly, by at most 0.91 degrees per step
    # (measured); the old motion jumped by 3-6 degrees up and down on consecutive steps
    rise = np.diff(angle[before])
    assert np.abs(rise[time[before][1:] > 0.005]).max() < 2.0
    # the fresh mesh is better than the worn one by more than the margin, and the shape that
    # settles on it freezes the flow without asking for another remesh
    after = time > remeshed_at
    assert angle[after].max() < angle[before][-1] - margin
    assert any(r["flow_frozen"] for r, a in zip(rows, after) if a)
    assert rows[-1]["time_s"] == pytest.approx(END_S, rel=1e-6)


# -- the attached ring (mesh.attached_layer) ------------------------------------------------------

#: The ring's start-up: the shape has settled by 0.12 s (L/D within 0.03 % from 0.1 s, measured)
SETTLED_S = 0.15
#: A written time after that, with the cell at rest in the camera's frame between the two
AT_REST_S = 0.2
#: After a remesh of the settled cell the shape settles again on the fresh mesh within ~50 ms
FRESH_S = 0.26


def _meridian(points):
    return np.c_[points[:, 0], np.hypot(points[:, 1], points[:, 2])]


def _membrane_points(mesh: PolyMesh) -> np.ndarray:
    """Whether each point is a point of a membrane cell."""
    starts = np.r_[0, np.cumsum(mesh.face_sizes)]
    membrane_cell = np.zeros(mesh.n_cells, bool)
    for name, cells in mesh.cell_zones.items():
        if name.startswith("membrane"):
            membrane_cell[cells] = True
    on_membrane = np.zeros(len(mesh.points), bool)
    for f in range(len(mesh.face_sizes)):
        cells = [mesh.owner[f]] + ([mesh.neighbour[f]] if f < len(mesh.neighbour) else [])
        if membrane_cell[cells].any():
            on_membrane[mesh.face_points[starts[f]:starts[f + 1]]] = True
    return on_membrane


def _predicted_ring(reference: PolyMesh, current_points: np.ndarray):
    """The ring's points as the attached layer claims to place them, computed here from the
    files alone: each fluid point of a fluid cell touching a band, not on a wall or an end, keeps
    its reference offset (along, across) from its foot on the nearest band surface segment of its
    own side, in that segment's current frame; on the axis only its axial position (the point
    slides along the axis). Returns {point: [candidate meridian positions]} (ties between segments
    meeting at the foot give more than one)."""
    mesh = reference
    starts = np.r_[0, np.cumsum(mesh.face_sizes)]
    faces = [mesh.face_points[starts[i]:starts[i + 1]] for i in range(len(mesh.face_sizes))]
    zone = np.full(mesh.n_cells, -1)  # -1 plasma, k cytosol k, -2 membrane
    for name, cells in mesh.cell_zones.items():
        if name.startswith("membrane"):
            zone[cells] = -2
        elif name.startswith("cytosol"):
            zone[cells] = int(name.split("_")[1])
    membrane_cell = zone == -2
    n_internal = len(mesh.neighbour)
    membrane_point = _membrane_points(mesh)
    cell_points = [set() for _ in range(mesh.n_cells)]
    for f, pts in enumerate(faces):
        cell_points[mesh.owner[f]].update(pts.tolist())
        if f < n_internal:
            cell_points[mesh.neighbour[f]].update(pts.tolist())
    excluded = np.zeros(len(mesh.points), bool)
    for patch in mesh.patches.values():
        if patch["type"] != "wedge":
            for f in range(patch["startFace"], patch["startFace"] + patch["nFaces"]):
                excluded[faces[f]] = True
    m0 = _meridian(mesh.points)
    segments = []  # (a, b, side)
    for f in range(n_internal):
        own, nei = mesh.owner[f], mesh.neighbour[f]
        if membrane_cell[own] == membrane_cell[nei]:
            continue
        pts = faces[f]
        a = pts[0]
        others = [p for p in pts if np.linalg.norm(m0[p] - m0[a]) > 1e-15]
        if others:
            segments.append((a, others[0], zone[nei if membrane_cell[own] else own]))
    side = {}
    for c in range(mesh.n_cells):
        if membrane_cell[c] or not membrane_point[list(cell_points[c])].any():
            continue
        for p in cell_points[c]:
            if not membrane_point[p] and not excluded[p]:
                side[p] = zone[c]
    m = _meridian(current_points)
    predicted = {}
    for p, s in side.items():
        found = []
        for a, b, z in segments:
            if z != s:
                continue
            ab = m0[b] - m0[a]
            t = float(np.clip(np.dot(m0[p] - m0[a], ab) / np.dot(ab, ab), 0, 1))
            o = m0[p] - m0[a] - t * ab
            tangent = ab / np.linalg.norm(ab)
            along, across = np.dot(o, tangent), np.dot(o, [-tangent[1], tangent[0]])
            now = m[b] - m[a]
            tn = now / np.linalg.norm(now)
            placed = m[a] + t * now + along * tn + across * np.array([-tn[1], tn[0]])
            if m0[p][1] == 0.0:
                placed[1] = 0.0
            found.append((np.dot(o, o), placed))
        best = min(d for d, _ in found)
        predicted[p] = [x for d, x in found if d <= best * (1 + 1e-9) + 1e-30]
    return predicted


def test_the_attached_ring_moves_with_the_membrane_and_the_settled_shape_needs_no_fresh_mesh(tmp_path):
    # capillary-1's start-up with the ring attached, the incremental smoothing and no settled
    # remesh: the ring's points are where the membrane's segments put them; the start-up's mesh
    # does not fold; a cell at rest leaves the fluid mesh at rest; and a fresh mesh of the settled
    # cell barely changes its shape. With the plain smoothing the same comparison moved L/D by
    # +2.6 % (0.6269 on the worn mesh, 0.6435 on the fresh one: the pressure's non-orthogonal
    # correction on the sheared ring, docs/decisions/mesh-motion.md); fresh meshes of one shape
    # scatter by 0.9 % among themselves, which sets the 1 % here
    build(progress=lambda *_: None)
    raw = load_scene("capillary-1")
    base_dir = raw.pop("_base_dir", None)
    raw["mesh"] = {"attached_layer": True, "smoothing": "incremental"}  # the ring alone
    raw["quality"] = {"remesh_settled_above_deg": 0}
    raw["time"].update({"end_s": AT_REST_S, "write_interval_s": SETTLED_S / 3})
    scene = resolve(raw, base_dir=base_dir)
    case = tmp_path / "ring"
    make_case(scene, case, progress=lambda *_: None)
    motion = (case / "constant" / "membraneProperties").read_text()
    assert "attachedLayer yes" in motion and "smoothing incremental" in motion
    assert cli(["run", str(case)]) == 0
    rbc = RbcCase(case)
    assert rbc.remesh_count() == 0
    rows = rbc.steps()
    assert max(r["max_non_orthogonality_deg"] for r in rows) < scene["quality"]["max_non_orthogonality_deg"]

    settled = rbc.latest_time()
    assert float(settled.name) == pytest.approx(AT_REST_S)
    reference = read_polymesh(case / "constant" / "polyMesh")
    current = read_points(settled / "polyMesh" / "points")
    predicted = _predicted_ring(reference, current)
    assert len(predicted) > 100
    m = _meridian(current)
    # the points are written to 15 significant digits (~1e-18 m here; measured up to 2e-17 m):
    # 1e-15 m is round-off, a billionth of the smallest cell
    worst = max(min(np.linalg.norm(m[p] - x) for x in xs) for p, xs in predicted.items())
    assert worst < 1e-15

    # At rest in the camera's frame (the flow frozen, a full step every 20) the fluid points move,
    # the camera's shift taken out, no further than the membrane's: the smoothing's change of
    # placement is a Laplacian's response to its held cells' move, bounded by it (measured 1.00
    # times the membrane's largest move from 0.15 to 0.2 s). The total placement, assembled on
    # the mesh it produced, moved them 7.9 times as far at the same times, and 107 times by
    # 0.45 s: the alternation that remeshed capillary-1's straight part
    def frame_points(time_dir):
        row = min(rows, key=lambda r: abs(r["time_s"] - float(time_dir.name)))
        points = read_points(time_dir / "polyMesh" / "points")
        points[:, 0] -= row["camera_shift_m"]
        return points
    before = frame_points(next(d for t, d in rbc.times() if t == pytest.approx(SETTLED_S)))
    moved = np.linalg.norm(frame_points(settled) - before, axis=1)
    on_membrane = _membrane_points(reference)
    assert moved[~on_membrane].max() <= 1.5 * moved[on_membrane].max()

    on_start_up_mesh = rows[-1]["aspect_ratio_0"]
    remesh(case, rbc.scene, settled.name, "test: a fresh mesh of the settled cell")
    assert cli(["run", str(case), "--end-s", str(FRESH_S)]) == 0
    on_fresh_mesh = RbcCase(case).steps()[-1]["aspect_ratio_0"]
    assert on_fresh_mesh == pytest.approx(on_start_up_mesh, rel=0.01)
