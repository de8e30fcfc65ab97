"""The cytosol placed from its membrane's inner surface (mesh.cytosol_placement: frames,
rbcFoam's cytosolFrames).

Every cytosol point off the membrane is carried by each inner surface segment's current frame
(its foot's fraction along the segment and its reference offset along and across it) and the
carried positions are averaged with the weights L/(d + h/2)^2 of the reference mesh. Checked after
real rbcFoam steps of the smoke cell against the same rule computed here from the files alone:
the placement has no memory, so at every written time it is the rule's for that time's membrane.
"""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from foamrbc.case import make_case
from foamrbc.case.rbc_case import RbcCase
from foamrbc.cli import main as cli
from foamrbc.foam import build, run_program
from foamrbc.mesh.measure import read_points, read_polymesh
from foamrbc.scene import load_scene, resolve

pytestmark = [pytest.mark.openfoam,
              pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")]


def _meridian(points):
    return np.c_[points[:, 0], np.hypot(points[:, 1], points[:, 2])]


def _frames_rule(reference, current_points):
    """{point: meridian position} of the cytosol's points as the rule places them for the membrane
    points of ``current_points``, from the files alone."""
    mesh = reference
    starts = np.r_[0, np.cumsum(mesh.face_sizes)]
    faces = [mesh.face_points[starts[i]:starts[i + 1]] for i in range(len(mesh.face_sizes))]
    n_internal = len(mesh.neighbour)
    membrane = np.zeros(mesh.n_cells, bool)
    membrane[mesh.cell_zones["membrane_0"]] = True
    cytosol = np.zeros(mesh.n_cells, bool)
    cytosol[mesh.cell_zones["cytosol_0"]] = True
    m0 = _meridian(mesh.points)
    on_membrane, in_cytosol = set(), set()
    for f, pts in enumerate(faces):
        cells = [mesh.owner[f]] + ([mesh.neighbour[f]] if f < n_internal else [])
        if membrane[cells].any():
            on_membrane.update(pts.tolist())
        if cytosol[cells].any():
            in_cytosol.update(pts.tolist())
    segments = []
    for f in range(n_internal):
        own, nei = mesh.owner[f], mesh.neighbour[f]
        if not ((membrane[own] and cytosol[nei]) or (membrane[nei] and cytosol[own])):
            continue
        a = faces[f][0]
        b = next(p for p in faces[f] if np.linalg.norm(m0[p] - m0[a]) > 1e-15)
        segments.append((a, b))
    a, b = np.array(segments).T
    length = np.linalg.norm(m0[b] - m0[a], axis=1)
    h = length.min()
    m = _meridian(current_points)
    placed = {}
    for p in sorted(in_cytosol - on_membrane):
        ab0 = m0[b] - m0[a]
        t = np.clip(np.einsum("ij,ij->i", m0[p] - m0[a], ab0) / length**2, 0, 1)
        o = m0[p] - m0[a] - t[:, None] * ab0
        t0 = ab0 / length[:, None]
        n0 = np.c_[-t0[:, 1], t0[:, 0]]
        along, across = np.einsum("ij,ij->i", o, t0), np.einsum("ij,ij->i", o, n0)
        w = length / (np.linalg.norm(o, axis=1) + 0.5 * h) ** 2
        ab = m[b] - m[a]
        tn = ab / np.linalg.norm(ab, axis=1)[:, None]
        nn = np.c_[-tn[:, 1], tn[:, 0]]
        carried = m[a] + t[:, None] * ab + along[:, None] * tn + across[:, None] * nn
        x = (w[:, None] * carried).sum(0) / w.sum()
        if m0[p][1] == 0.0:
            x[1] = 0.0
        placed[p] = x
    return placed


def test_the_cytosol_is_where_its_membranes_frames_put_it(tmp_path):
    build(progress=lambda *_: None)
    raw = load_scene("smoke")
    base_dir = raw.pop("_base_dir", None)
    raw["physics"]["frame"] = "ale"
    raw["time"].update({"end_s": 4e-3, "dt_s": 2e-4, "max_dt_s": 2e-4, "adaptive": False,
                        "write_interval_s": 2e-3})
    raw["mesh"].update({"cytosol_placement": "frames", "attached_layer": True, "smoothing": "incremental"})
    scene = resolve(raw, base_dir=base_dir)
    case = tmp_path / "frames"
    make_case(scene, case, progress=lambda *_: None)
    assert "cytosolPlacement frames" in (case / "constant" / "membraneProperties").read_text()
    assert cli(["run", str(case)]) == 0
    rbc = RbcCase(case)
    assert len(rbc.steps()) == 20 and rbc.remesh_count() == 0
    reference = read_polymesh(case / "constant" / "polyMesh")
    for _, time_dir in [t for t in rbc.times() if t[0] > 0]:
        current = read_points(time_dir / "polyMesh" / "points")
        placed = _frames_rule(reference, current)
        assert len(placed) > 100
        m = _meridian(current)
        # points are written to 15 significant digits (~1e-20 m here): 1e-15 m is round-off
        worst = max(np.linalg.norm(m[p] - x) for p, x in placed.items())
        assert worst < 1e-15
    # the cell moved: the check above is not of a mesh at rest
    assert rbc.steps()[-1]["centroid_x_m_0"] - rbc.steps()[0]["centroid_x_m_0"] > 1e-6


#: The relaxation's threshold for the test below: low, so that it has faces to straighten on the
#: smoke cell's fresh mesh (the lowest mesh.relax_above_deg allows)
RELAX_DEG = 20.0


def test_the_relaxation_straightens_the_plasma_and_leaves_the_frames_cytosol_alone(tmp_path):
    """With mesh.relax_above_deg the plasma's faces are straightened, the cytosol's points are not
    moved: relaxed, the cytosol biased L/D low against fresh meshes at a narrowing's entrance (-3 to
    -4 %, docs/decisions/mesh-motion.md). At every written time the cytosol is the frames' rule's."""
    build(progress=lambda *_: None)
    mean = {}
    for relax in (0.0, RELAX_DEG):
        raw = load_scene("smoke")
        base_dir = raw.pop("_base_dir", None)
        raw["physics"]["frame"] = "ale"
        raw["time"].update({"end_s": 2e-3, "dt_s": 2e-4, "max_dt_s": 2e-4, "adaptive": False,
                            "write_interval_s": 2e-3})
        raw["mesh"].update({"cytosol_placement": "frames", "attached_layer": True, "smoothing": "incremental",
                            "relax_above_deg": relax})
        case = tmp_path / f"relax-{relax:g}"
        make_case(resolve(raw, base_dir=base_dir), case, progress=lambda *_: None)
        assert cli(["run", str(case)]) == 0
        rbc = RbcCase(case)
        time, time_dir = rbc.times()[-1]
        assert time > 0
        out = case / "quality.json"
        run_program("foamrbcMeshQuality", case, ["-time", time_dir.name, "-output", str(out)])
        mean[relax] = json.loads(out.read_text())["regions"]["plasma"]["mean_non_orthogonality_deg"]
        current = read_points(time_dir / "polyMesh" / "points")
        placed = _frames_rule(read_polymesh(case / "constant" / "polyMesh"), current)
        m = _meridian(current)
        # written to 15 significant digits (~1e-20 m here): 1e-15 m is round-off
        assert max(np.linalg.norm(m[p] - x) for p, x in placed.items()) < 1e-15, relax
    # measured: the plasma's mean face 9.34 -> 8.41 deg
    assert mean[RELAX_DEG] < mean[0.0] - 0.5
