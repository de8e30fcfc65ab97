"""Remeshing keeps the membrane band node for node (foamrbc.remesh).

A remesh must not touch the membrane: rbcFoam's state is the membrane points and their reference
positions, and the membrane cells are incompressible (rbcFoam holds each at its volume). The band
given to the mesher used to be rebuilt with straight interior layers, which changed membrane cell
volumes by up to 3 % per remesh on the parachute case.
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from foamrbc.case import make_case
from foamrbc.foam.fields import read_internal_field, write_vector_list
from foamrbc.mesh.measure import cell_volumes, faces_between, read_points, read_polymesh, zone_points
from foamrbc.run.remesh import remesh
from foamrbc.scene import load_scene
from foamrbc.case.rbc_case import RbcCase

pytestmark = [pytest.mark.openfoam,
              pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")]


def _surface_points(mesh, zone_a, zone_b):
    offsets = np.concatenate([[0], np.cumsum(mesh.face_sizes)])
    return {int(p) for f in faces_between(mesh, zone_a, zone_b)
            for p in mesh.face_points[offsets[f]:offsets[f + 1]]}


def test_remesh_keeps_a_deformed_membrane_band_node_for_node(tmp_path):
    scene = load_scene("smoke")
    case = tmp_path / "smoke"
    make_case(scene, case, progress=lambda *_: None)
    mesh = read_polymesh(case / "constant" / "polyMesh")

    # a deformed state: the band's interior layers pushed off the straight line between the
    # surfaces (by up to 20 % of a layer's thickness), as the flow leaves them
    band = zone_points(mesh, "membrane_0")
    surfaces = _surface_points(mesh, "membrane_0", "plasma") | _surface_points(mesh, "membrane_0", "cytosol_0")
    interior = np.array(sorted(set(band.tolist()) - surfaces))
    assert len(interior) > 0
    points = mesh.points.copy()
    layer = scene["membrane"]["thickness_um"] * 1e-6 / scene["mesh"]["membrane_layers"]
    shift = 0.2 * layer * np.sin(points[interior, 0] / 0.7e-6)
    points[interior, 0] += shift
    now = case / "0.0001"
    (now / "polyMesh").mkdir(parents=True)
    shutil.copyfile(case / "constant" / "polyMesh" / "points", now / "polyMesh" / "points")
    text = (now / "polyMesh" / "points").read_text()
    head, body = text.split("(\n", 1)[0], text.split("(\n", 1)[1]
    rows = "\n".join(f"({x:.17g} {y:.17g} {z:.17g})" for x, y, z in points)
    (now / "polyMesh" / "points").write_text(head + "(\n" + rows + "\n)\n")
    for name in ("U", "p"):
        shutil.copyfile(case / "0" / name, now / name)
    # rbcFoam writes the reference configuration when it starts; here: the undeformed mesh
    write_vector_list(case / "constant" / "pointReference", "pointReference", mesh.points)
    deformed = read_polymesh(case / "constant" / "polyMesh")
    deformed.points = read_points(now / "polyMesh" / "points")
    np.testing.assert_allclose(deformed.points, points, rtol=0, atol=1e-20)
    before = np.sort(cell_volumes(deformed)[deformed.cell_zones["membrane_0"]])

    summary = remesh(case, scene, "0.0001", "test")
    assert RbcCase(case).remesh_count() == 1 and not summary["resampled"]

    new = read_polymesh(case / "constant" / "polyMesh")
    after = np.sort(cell_volumes(new)[new.cell_zones["membrane_0"]])
    assert len(after) == len(before)
    np.testing.assert_allclose(after, before, rtol=1e-9)
    # every band point kept, and its reference position too (here: the undeformed mesh's)
    kept = zone_points(new, "membrane_0")
    old_band = {tuple(np.round(points[p] / 1e-12)) for p in band}
    assert all(tuple(np.round(new.points[p] / 1e-12)) in old_band for p in kept)
    reference = read_points(case / "constant" / "pointReference")
    for p in kept:
        i = int(np.argmin(np.linalg.norm(points[band] - new.points[p], axis=1)))
        np.testing.assert_allclose(reference[p], mesh.points[band[i]], atol=1e-15)
    assert read_internal_field(now / "U", n_cells=new.n_cells).shape == (new.n_cells, 3)


def test_a_camera_remesh_refits_the_window_to_where_the_cells_are(tmp_path):
    # A train's cells drift relative to the window's centre in a varying radius; a remesh makes
    # the window the cells' extent plus the scene's margins again (layout.window_around). Here the
    # smoke cell is carried 2 um downstream inside an unchanged window: the new window follows it.
    from foamrbc.scene import layout
    from foamrbc.scene import resolve

    raw = load_scene("smoke")
    base_dir = raw.pop("_base_dir", None)
    raw["physics"]["frame"] = "camera"
    scene = resolve(raw, base_dir=base_dir)
    case = tmp_path / "smoke-camera"
    make_case(scene, case, progress=lambda *_: None)
    mesh = read_polymesh(case / "constant" / "polyMesh")
    write_vector_list(case / "constant" / "pointReference", "pointReference", mesh.points)
    cell = np.union1d(zone_points(mesh, "membrane_0"), zone_points(mesh, "cytosol_0"))
    points = mesh.points.copy()
    points[cell, 0] += 2e-6
    now = case / "0.0001"
    (now / "polyMesh").mkdir(parents=True)
    text = (case / "constant" / "polyMesh" / "points").read_text()
    head = text.split("(\n", 1)[0]
    rows = "\n".join(f"({x:.17g} {y:.17g} {z:.17g})" for x, y, z in points)
    (now / "polyMesh" / "points").write_text(head + "(\n" + rows + "\n)\n")
    for name in ("U", "p"):
        shutil.copyfile(case / "0" / name, now / name)

    band = zone_points(mesh, "membrane_0")
    expected = layout.window_around(scene, points[band, 0].min(), points[band, 0].max())
    before = layout.window(scene)
    assert expected.x_min == pytest.approx(before.x_min + 2e-6, abs=0.05e-6)  # the cell's extent moved

    remesh(case, scene, "0.0001", "test")
    new = read_polymesh(case / "constant" / "polyMesh")
    assert new.points[:, 0].min() == pytest.approx(expected.x_min, abs=1e-12)
    assert new.points[:, 0].max() == pytest.approx(expected.x_max, abs=1e-12)
