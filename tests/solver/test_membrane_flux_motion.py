"""The membrane's outer surface sweeps the volume its face fluxes carry (membraneFluxMotion).

Checked from the written case, independently of the solver's own bookkeeping: for each step the
volume every outer membrane face sweeps is computed in 3D from its points before and after the
step (the points move on straight lines, so the swept volume is the time integral of the mean
vertex displacement against the face's area vector, quadratic in time: Simpson's rule is exact),
and compared with phi dt, the step's face flux, in the smooth modes cos(k pi s) along the outer
surface (s its arc length) that rbcFoam makes follow the flux (RBC membraneFluxModes, 4 here). With the
flux-following motion they agree to the projection's tolerance and the red cell keeps its volume
with the restoring dilation switched off; with the points moved by interpolated velocities alone
they do not, and it does not.
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from foamrbc.case import make_case
from foamrbc.foam import build, run_program
from foamrbc.foam.build import built_env
from foamrbc.foam.fields import read_internal_field
from foamrbc.mesh.measure import outer_membrane_faces, read_points, read_polymesh
from foamrbc.scene import load_scene, resolve
from foamrbc.verification.controls import set_rbc_controls
from foamrbc.case.rbc_case import RbcCase

pytestmark = [pytest.mark.openfoam, pytest.mark.build,
              pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")]

STEPS = 4
# more than rbcFoam's default (1: the cell's volume), to check the modes' machinery
MODES = 4


def _run(directory, follows_flux: bool):
    raw = load_scene("smoke")
    base = raw.pop("_base_dir", None)
    raw["time"].update({"end_s": STEPS * 1e-4, "write_interval_s": 1e-4})
    case = directory / ("flux" if follows_flux else "interpolated")
    make_case(resolve(raw, base_dir=base), case, progress=lambda *_: None)
    # the dilation off: the volume recorded is the one the motion keeps
    set_rbc_controls(case, {"conserveVolume": False, "membraneFollowsFlux": follows_flux,
                            "membraneFluxModes": MODES})
    run_program("rbcFoam", case, env=built_env())
    return case


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    build(progress=lambda *_: None)
    directory = tmp_path_factory.mktemp("flux-motion")
    return {follows: _run(directory, follows) for follows in (True, False)}


def _times(case):
    return [d for _, d in RbcCase(case).times()]


def _swept_volumes(mesh, faces, before, after):
    """Signed volume each face sweeps (along its owner-to-neighbour normal) as its points move
    on straight lines from ``before`` to ``after``. Per fan triangle from the first point (the
    faces are planar): int_0^1 mean(d) . A(t) dt, d its vertices' displacements and A(t) its
    area vector at time t, the velocity being linear over the triangle."""
    offsets = np.concatenate([[0], np.cumsum(mesh.face_sizes)])
    swept = np.zeros(len(faces))
    for i, f in enumerate(faces):
        labels = mesh.face_points[offsets[f]:offsets[f + 1]]
        for j in range(1, len(labels) - 1):
            tri = labels[[0, j, j + 1]]
            x0, d = before[tri], after[tri] - before[tri]

            def area(t):
                x = x0 + t * d
                return 0.5 * np.cross(x[1] - x[0], x[2] - x[0])

            simpson = (area(0.0) + 4 * area(0.5) + area(1.0)) / 6
            swept[i] += float(np.dot(d.mean(axis=0), simpson))
    return swept


def _outer_surface_modes(mesh, faces):
    """Weights (MODES, n) of the outer faces in the modes cos(k pi s), s the arc length to a
    face's middle along the surface from one axis end, over the surface's length."""
    offsets = np.concatenate([[0], np.cumsum(mesh.face_sizes)])
    meridian = np.column_stack([mesh.points[:, 0], np.hypot(mesh.points[:, 1], mesh.points[:, 2])])
    # a face's two meridian positions (its front and back points share them)
    ends = []
    for f in faces:
        keys = {tuple(np.round(meridian[p] * 1e12).astype(int)) for p in mesh.face_points[offsets[f]:offsets[f + 1]]}
        assert len(keys) == 2, keys
        ends.append(sorted(keys))
    touching = {}
    for i, pair in enumerate(ends):
        for key in pair:
            touching.setdefault(key, []).append(i)
    start = next(key for key, fs in touching.items() if len(fs) == 1)
    order, arc, length, key = [], [], 0.0, start
    while len(order) < len(faces):
        i = next(f for f in touching[key] if f not in order)
        other = ends[i][1] if ends[i][0] == key else ends[i][0]
        step = np.linalg.norm(np.subtract(other, key)) * 1e-12
        order.append(i)
        arc.append(length + step / 2)
        length += step
        key = other
    s = np.empty(len(faces))
    s[order] = np.array(arc) / length
    return np.cos(np.pi * np.arange(MODES)[:, None] * s[None, :])


def _sweep_mismatch(case):
    """Per step: the largest |mode of (swept volume - phi dt)| over the outer membrane faces'
    smooth modes, relative to the step's sum of |phi dt|."""
    mesh = read_polymesh(case / "constant" / "polyMesh")
    faces = outer_membrane_faces(mesh, 0)
    # swept volumes and fluxes along the faces' normals; the modes take them outward
    outward = np.where(np.isin(mesh.owner[faces], mesh.cell_zones["membrane_0"]), 1.0, -1.0)
    modes = _outer_surface_modes(mesh, faces) * outward
    times = _times(case)
    assert len(times) == STEPS + 1, [t.name for t in times]
    mismatches = []
    for before_dir, after_dir in zip(times, times[1:]):
        before = mesh.points if before_dir.name == "0" else read_points(before_dir / "polyMesh" / "points")
        after = read_points(after_dir / "polyMesh" / "points")
        dt = float(after_dir.name) - float(before_dir.name)
        flux = read_internal_field(after_dir / "phi")[faces] * dt
        swept = _swept_volumes(mesh, faces, before, after)
        mismatches.append(np.abs(modes @ (swept - flux)).max() / np.abs(flux).sum())
    return np.array(mismatches)


def _volumes(case):
    v0 = float((case / "constant" / "redCellVolumes0").read_text().split("(")[-1].split(")")[0])
    rows = RbcCase(case).steps()
    assert all(float(r["volume_correction_0"]) == 0 for r in rows)
    return np.array([float(r["volume_m3_0"]) for r in rows]) / v0 - 1


def test_outer_surface_sweeps_its_flux_and_the_cell_keeps_its_volume(cases):
    mismatch = _sweep_mismatch(cases[True])
    # the projection stops at 1e-10 of a membrane cell's int r dA per mode, and the points are
    # written with 15 digits (measured: 2e-10 of the sum of |phi dt|); 1e-6 leaves room for both
    assert mismatch.max() < 1e-6, mismatch
    # the volume then changes by dt times the net flux into the cell, the pressure equation's
    # residual (measured: 3e-12 here, 1e-12 per step on the straight 8.5 um capillary)
    assert np.abs(_volumes(cases[True])).max() < 1e-9


def test_interpolated_point_motion_does_not(cases):
    # the same steps with the points moved by the interpolated cell velocities: the faces sweep
    # something else than their fluxes (measured: 2.5e-3 in the smooth modes), and the volume
    # drifts (+1.6e-4 per step)
    mismatch = _sweep_mismatch(cases[False])
    assert mismatch.max() > 1e-3, mismatch
    assert np.abs(_volumes(cases[False])).max() > 1e-7
