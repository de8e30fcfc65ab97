"""The relaxation of bad faces (orthogonalRelaxation, mesh.relax_above_deg) on a distorted wedge mesh.

The seed cell's camera window, its fluid points (plasma and cytosol, not the membrane, not the
boundary) jittered by a fixed random field until faces reach ~70 degrees, is relaxed by
foamrbcMeshQuality -relax, which runs rbcFoam's orthogonalRelaxation on it and writes the points
back. Judged by OpenFOAM's own quality functions (foamrbcMeshQuality's figures equal checkMesh's,
tests/solver/test_foam.py), not by the relaxation's meridian estimate.
"""

from __future__ import annotations

import json
import shutil
from collections import Counter

import numpy as np
import pytest

from foamrbc.foam import build, run_program
from foamrbc.geometry import ConstantProfile, rbc_shape
from foamrbc.mesh.measure import read_points, read_polymesh
from foamrbc.mesh.meridian import mesh_meridian

from test_mesh import SEED_WINDOW, UM, write_case

pytestmark = [pytest.mark.openfoam, pytest.mark.build,
              pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")]

#: The threshold relaxed to. The relaxation estimates each face's angle from the centroids of the
#: cells' volumes of revolution; on the mesh of the throat's entrance that estimate was within
#: 0.1 deg of OpenFOAM's, so the relaxed mesh may exceed the threshold by that much
ABOVE_DEG = 45.0
ESTIMATE_DEG = 0.1


def _jittered_seed_mesh(amplitude: float):
    """The seed cell's window with its movable points displaced at random by amplitude x the local
    cell size (fixed seed), the membrane's points and the boundary's (axis points along x only) kept."""
    mesh = mesh_meridian(ConstantProfile(4.25 * UM), [(rbc_shape("seed"), 0.0)], *SEED_WINDOW)
    points = mesh.points.copy()
    fixed = np.zeros(len(points), bool)
    for i, face in enumerate(mesh.faces):
        if mesh.zone[i].startswith("membrane"):
            fixed[face] = True
    edges = Counter()
    for face in mesh.faces:
        for a, b in zip(face, np.roll(face, -1)):
            edges[tuple(sorted((int(a), int(b))))] += 1
    on_axis = points[:, 1] == 0.0
    for (a, b), n in edges.items():
        if n == 1 and not (on_axis[a] and on_axis[b]):
            fixed[[a, b]] = True
    size = np.full(len(points), np.inf)
    for face in mesh.faces:
        u, v = points[face][1] - points[face][0], points[face][-1] - points[face][0]
        h = np.sqrt(abs(u[0] * v[1] - u[1] * v[0]))
        size[face] = np.minimum(size[face], h)
    step = np.random.default_rng(7).uniform(-1, 1, points.shape) * amplitude * size[:, None]
    step[fixed] = 0
    step[on_axis, 1] = 0
    mesh.points = points + step
    return mesh


def _quality(case, *args):
    out = case / "quality.json"
    run_program("foamrbcMeshQuality", case, ["-output", str(out), *args])
    return json.loads(out.read_text())["regions"]["mesh"]


def _jittered_case(case, amplitude: float):
    """The jittered window written as a case: its polyMesh directory, points and quality."""
    build(progress=lambda *_: None)
    polymesh, _ = write_case(case, _jittered_seed_mesh(amplitude))
    return polymesh, read_points(polymesh / "points"), _quality(case)


def test_relaxation_straightens_the_bad_faces_and_moves_only_fluid_points(tmp_path):
    polymesh, before_points, before = _jittered_case(tmp_path, 0.35)
    assert before["max_non_orthogonality_deg"] > 60, "the jitter must make bad faces to relax"

    after = _quality(tmp_path, "-relax", str(ABOVE_DEG))
    after_points = read_points(polymesh / "points")
    assert after["max_non_orthogonality_deg"] <= ABOVE_DEG + ESTIMATE_DEG
    assert after["min_cell_volume_m3"] > 0
    assert after["max_skewness"] <= max(before["max_skewness"], 1.0) + 1e-6
    assert after["mean_non_orthogonality_deg"] < before["mean_non_orthogonality_deg"]

    moved = np.any(after_points != before_points, axis=1)
    assert moved.sum() > 0
    base = read_polymesh(polymesh)
    offsets = np.concatenate([[0], np.cumsum(base.face_sizes)])
    # the membrane's points and the boundary's (wall, inlet, outlet) are exactly where they were
    for name, cells in base.cell_zones.items():
        if name.startswith("membrane"):
            faces = np.flatnonzero(np.isin(base.owner, cells))
            pts = np.concatenate([base.face_points[offsets[f]:offsets[f + 1]] for f in faces])
            assert not moved[pts].any(), name
    for name in ("wall", "inlet", "outlet"):
        patch = base.patches[name]
        faces = range(patch["startFace"], patch["startFace"] + patch["nFaces"])
        pts = np.concatenate([base.face_points[offsets[f]:offsets[f + 1]] for f in faces])
        assert not moved[pts].any(), name
    # axis points stay on the axis; every point keeps its wedge plane (a front point and its
    # partner on the back wedge have the same meridian position)
    r_before = np.hypot(before_points[:, 1], before_points[:, 2])
    on_axis = r_before < 1e-15
    assert np.all(after_points[on_axis, 1:] == 0)
    angle = np.arctan2(after_points[~on_axis, 2], after_points[~on_axis, 1])
    assert np.allclose(angle, np.arctan2(before_points[~on_axis, 2], before_points[~on_axis, 1]), atol=1e-12)
    meridian = np.round(np.c_[after_points[:, 0], np.hypot(after_points[:, 1], after_points[:, 2])] / 1e-12)
    front = np.unique(meridian[~on_axis & (after_points[:, 2] > 0)], axis=0)
    back = np.unique(meridian[~on_axis & (after_points[:, 2] < 0)], axis=0)
    assert front.shape == back.shape and np.array_equal(front, back)


#: The gradient the optimiser follows is the penalty's, differentiated by hand; central differences
#: with a step of 1e-4 of the smallest cell's size err by O(step^2) on the smooth terms and O(step)
#: where a term just switches on, which puts them within ~1e-6 of the largest component (measured
#: 4.5e-7 to 6.8e-7 on capillary-1's camera window); a wrong derivative of any one term is off by
#: its own size, orders above that
GRADIENT_CHECK = 1e-5


def test_relaxation_follows_the_penalty_s_own_gradient(tmp_path):
    import re

    _jittered_case(tmp_path, 0.35)
    control = tmp_path / "system" / "controlDict"
    control.write_text(control.read_text() + "DebugSwitches { orthogonalRelaxation 2; }\n")
    _quality(tmp_path, "-relax", str(ABOVE_DEG))
    log = (tmp_path / "log.foamrbcMeshQuality").read_text()
    checks = [float(x) for x in re.findall(r"gradient against central differences: (\S+) of", log)]
    assert checks, "the debug switch must print the gradient check"
    assert max(checks) < GRADIENT_CHECK


def _meridian_cells_and_edges(mesh):
    """Each cell's meridian area and the lengths of its front face's edges."""
    from foamrbc.post.case_mesh import front_faces, meridian_coordinates

    _, labels = front_faces(mesh)
    xr = meridian_coordinates(mesh.points)
    polygons = [xr[face] for face in labels]
    areas = np.array([abs(np.dot(p[:, 0], np.roll(p[:, 1], -1)) - np.dot(np.roll(p[:, 0], -1), p[:, 1])) / 2
                      for p in polygons])
    edges = np.concatenate([np.linalg.norm(p - np.roll(p, 1, axis=0), axis=1) for p in polygons])
    return areas, edges


#: Fractions of its length and area on the reference mesh (rbcFoam's: the mesh as made; the
#: utility's: the mesh it is given, here the jittered one) below which a face and a cell are
#: penalised (orthogonalRelaxation.H: shortBelow, smallBelow). Without those terms a relaxation
#: to 35 deg of this jitter shortened a face to 0.226 of its length, and one to 45 deg of the
#: standard ALE's mesh at the throat's entrance a face to 0.013 (docs/decisions/mesh-motion.md)
SHORT_BELOW = 0.25
SMALL_BELOW = 0.2


def test_relaxation_does_not_collapse_a_face_or_flatten_a_cell_to_ease_the_angles(tmp_path):
    from dataclasses import replace

    polymesh, before_points, before = _jittered_case(tmp_path, 0.45)
    assert before["max_non_orthogonality_deg"] > 70, "the jitter must make bad faces to relax"
    base = read_polymesh(polymesh)
    after = _quality(tmp_path, "-relax", "35")
    assert after["max_non_orthogonality_deg"] <= 35 + ESTIMATE_DEG
    areas_before, edges_before = _meridian_cells_and_edges(base)
    areas_after, edges_after = _meridian_cells_and_edges(replace(base, points=read_points(polymesh / "points")))
    real = edges_before > 0  # the axis's collapsed edges
    # soft penalties: measured 0.514 of the length and 0.524 of the area at the least
    assert (edges_after[real] / edges_before[real]).min() > SHORT_BELOW
    assert (areas_after / areas_before).min() > SMALL_BELOW


def test_relaxation_leaves_a_good_mesh_alone(tmp_path):
    polymesh, before_points, before = _jittered_case(tmp_path, 0.0)
    threshold = before["max_non_orthogonality_deg"] + 5
    _quality(tmp_path, "-relax", str(threshold))
    assert np.array_equal(read_points(polymesh / "points"), before_points)


#: capillary-1's start-up: the seed cell turns into a parachute in its first ~50 ms and the plain
#: motion wears the worst face from 39 to ~61 degrees (tests/solver/test_mesh_motion_startup.py)
START_UP_S = 0.05
#: The relaxed runs measured at the throat's entrance stayed within 1.5 deg of the threshold
#: (45.0-46.5 deg): the relaxation stops on a small move with a residual penalty of ~1e-3, and the
#: volume correction's dilation moves the points once more after it
RELAXED_MARGIN_DEG = 3.0


def _start_up(tmp_path, name, **mesh):
    """capillary-1's start-up with the default motion and mesh's keys: its steps, and the plasma's
    worst face at the end (foamrbcMeshQuality per zone; steps.csv holds the whole mesh's)."""
    from foamrbc.case import make_case
    from foamrbc.case.rbc_case import RbcCase
    from foamrbc.cli import main as cli
    from foamrbc.scene import load_scene, resolve

    raw = load_scene("capillary-1")
    base_dir = raw.pop("_base_dir", None)
    raw["time"].update({"end_s": START_UP_S, "write_interval_s": START_UP_S})
    # the default motion (no ring, no relaxation) with mesh's keys, not the scene's own
    raw["mesh"] = dict(mesh)
    raw["quality"] = {"remesh": False}
    case = tmp_path / name
    make_case(resolve(raw, base_dir=base_dir), case, progress=lambda *_: None)
    assert cli(["run", str(case)]) == 0
    rbc = RbcCase(case)
    end = rbc.latest_time()
    out = case / "quality.json"
    run_program("foamrbcMeshQuality", case, ["-time", end.name, "-output", str(out)])
    plasma = json.loads(out.read_text())["regions"]["plasma"]["max_non_orthogonality_deg"]
    return rbc.steps(), plasma


def test_a_relaxed_start_up_keeps_its_plasma_s_worst_face_at_the_threshold_and_the_same_shape(tmp_path):
    # the relaxation moves the plasma's points only (relaxed, the cytosol biased L/D by -3 to -4 %
    # against fresh meshes at a narrowing's entrance, docs/decisions/mesh-motion.md): the plasma's
    # worst face is held at the threshold (measured 45.03 deg against the plain motion's 60.43),
    # the cytosol's is the plain motion's (63.7 deg)
    build(progress=lambda *_: None)
    plain, plasma_plain = _start_up(tmp_path, "plain")
    relaxed, plasma_relaxed = _start_up(tmp_path, "relaxed", relax_above_deg=ABOVE_DEG)
    assert plasma_plain > ABOVE_DEG + 10, "the start-up must wear the plain mesh for the test to mean anything"
    assert plasma_relaxed <= ABOVE_DEG + RELAXED_MARGIN_DEG
    # the relaxation moves fluid points only: the cell's shape and speed at the end of the
    # start-up are the plain run's to within what the mesh can change (the plain mesh is worn to
    # ~60 degrees there, and a worn mesh biases L/D by up to 3.5 %, docs/decisions/mesh-motion.md;
    # measured: L/D -0.88 %, U_cell -0.24 %)
    assert relaxed[-1]["time_s"] == pytest.approx(plain[-1]["time_s"], rel=1e-9)
    assert relaxed[-1]["aspect_ratio_0"] == pytest.approx(plain[-1]["aspect_ratio_0"], rel=0.015)
    assert relaxed[-1]["velocity_x_m_s_0"] == pytest.approx(plain[-1]["velocity_x_m_s_0"], rel=0.005)
