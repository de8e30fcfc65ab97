"""rbcFoam's hourglass damping of the membrane cells (membraneHourglass).

A membrane cell's F is the least-squares affine fit of its points, so some point patterns change
neither F nor the stress. One outer membrane node displaced across the membrane, with its reference
position left where it was, is such a pattern for the most part: the elastic force barely pushes it
back, the damping must.
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from foamrbc.case import make_case
from foamrbc.foam import run_program
from foamrbc.foam.build import built_env
from foamrbc.foam.fields import write_vector_list
from foamrbc.mesh.measure import outer_membrane_faces, read_polymesh
from foamrbc.scene import load_scene, resolve
from foamrbc.verification.controls import set_rbc_controls
from foamrbc.case.rbc_case import RbcCase

pytestmark = [pytest.mark.openfoam, pytest.mark.build,
              pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")]

STEPS = 6


def _hourglass_series(root, omega: float, spike_m: float) -> np.ndarray:
    raw = load_scene("smoke")
    base_dir = raw.pop("_base_dir", None)
    dt = 1e-4
    raw["time"].update({"end_s": STEPS * dt, "dt_s": dt, "max_dt_s": dt, "write_interval_s": STEPS * dt})
    case = root / f"omega{omega:g}-spike{spike_m:g}"
    make_case(resolve(raw, base_dir=base_dir), case, progress=lambda *_: None)
    # the membrane cell volume projection would hold the spike (its cells' volumes on the initial
    # mesh are its targets; with it the damped spike falls 6.8 -> 2.0 nm in 6 steps, not 0.97),
    # and so would the outer surface's flux projection, which takes the cells' volumes with it:
    # both off, so the damping is seen on its own
    set_rbc_controls(case, {"hourglassDamping": omega, "conserveMembraneCells": False,
                            "membraneFollowsFlux": False})
    if spike_m:
        # the outermost node of the cell's outer surface (and its twin on the other wedge plane)
        # moves radially outward on the initial mesh; its reference position stays (written here,
        # or rbcFoam would take the initial mesh as the reference)
        mesh = read_polymesh(case / "constant" / "polyMesh")
        starts = np.concatenate([[0], np.cumsum(mesh.face_sizes)[:-1]])
        outer = np.unique(np.concatenate([mesh.face_points[starts[f]:starts[f] + mesh.face_sizes[f]]
                                          for f in outer_membrane_faces(mesh, 0)]))
        write_vector_list(case / "constant" / "pointReference", "pointReference", mesh.points)
        points = mesh.points.copy()
        r = np.hypot(points[:, 1], points[:, 2])
        top = outer[np.argmax(r[outer])]
        twins = outer[(np.abs(points[outer, 0] - points[top, 0]) < 1e-12)
                      & (np.abs(r[outer] - r[top]) < 1e-12)]
        assert len(twins) == 2
        points[twins, 1:] *= (r[top] + spike_m) / r[top]
        write_vector_list(case / "constant" / "polyMesh" / "points", "points", points)
    run_program("rbcFoam", case, env=built_env())
    return np.array([float(r["membrane_hourglass_m"]) for r in RbcCase(case).steps()])


def test_damping_removes_a_spike_the_stress_does_not_see(tmp_path):
    spike = 20e-9  # 30 % of a 67 nm membrane layer
    damped = _hourglass_series(tmp_path, 0.5, spike)
    free = _hourglass_series(tmp_path, 0.0, spike)
    smooth = _hourglass_series(tmp_path, 0.5, 0.0)
    assert len(damped) == len(free) == STEPS
    # the same spike seen at the first step: the part of its cells' mismatch that differs from its
    # neighbours' (measured 6.8 nm of the 20 nm; the rest is strain F sees, or smooth)
    assert damped[0] == pytest.approx(free[0], rel=0.05) and damped[0] > 0.2 * spike
    # undamped, the stress leaves nearly all of it (measured: 95 % after 6 steps); damped it falls
    # every step, down to the level of the deforming cell's own (measured 6.8 -> 3.1 -> 1.9 -> 1.3
    # -> 1.0 -> 0.97 nm; the smooth cell reaches 0.85 nm by step 6)
    assert free[-1] > 0.8 * free[0]
    assert np.all(np.diff(damped) < 0) and damped[-1] < 0.25 * damped[0]
    # the smooth cell's (a curved membrane on a non-uniform grid, measured 0.33 nm at the first
    # step) is small beside the spike's
    assert smooth[0] < 0.1 * damped[0]
