"""Poiseuille flow in an empty 8.5 um capillary made by make-case and solved by stock simpleFoam.

Checks the mesh, the wedge, the face-averaged outlet profile and the inlet p = 0 reference
together against the exact solution: pressure drop 8 mu L Q/(pi R^4) and the parabola.
The 1 % tolerances are the issue's; the discretisation error on this 17-cells-per-radius mesh
is about 0.2 % (second-order FV, measured), so the test has margin but would catch a wrong
factor of the wedge, the viscosity or the profile.
"""

from __future__ import annotations

import math
import shutil

import numpy as np
import pytest

from foamrbc.scene import layout
from foamrbc.case import make_case
from foamrbc.foam import run_program
from foamrbc.foam.fields import read_internal_field
from foamrbc.run import plasma_resistance, run_case
from foamrbc.scene import load_scene
from foamrbc.case.rbc_case import RbcCase

pytestmark = [pytest.mark.openfoam,
              pytest.mark.skipif(shutil.which("simpleFoam") is None, reason="OpenFOAM not installed")]


@pytest.fixture(scope="module")
def solved_case(tmp_path_factory):
    case = tmp_path_factory.mktemp("poiseuille") / "case"
    scene = load_scene("poiseuille")
    make_case(scene, case, progress=lambda *_: None)
    run_case(case)
    return case, scene


def latest_time(case):
    return RbcCase(case).latest_time()


def test_pressure_drop_matches_poiseuille(solved_case):
    case, scene = solved_case
    res = plasma_resistance(case, scene)
    r = scene["capillary"]["radius_um"] * 1e-6
    length = layout.window(scene).length
    q = layout.flow_rate(scene)
    mu = scene["fluid"]["plasma_viscosity_Pa_s"]
    exact = 8 * mu * length * q / (math.pi * r**4)
    assert res["delta_p_Pa"] == pytest.approx(exact, rel=0.01)


def test_mid_length_profile_is_the_parabola(solved_case):
    case, scene = solved_case
    run_program("postProcess", case, ["-func", "writeCellCentres", "-latestTime"])
    t = latest_time(case)
    centres = read_internal_field(t / "C")
    u = read_internal_field(t / "U")
    win = layout.window(scene)
    x_mid = 0.5 * (win.x_min + win.x_max)
    column = np.abs(centres[:, 0] - x_mid) < 0.6 * scene["mesh"]["size_um"] * 1e-6
    column &= np.abs(centres[:, 0] - centres[column, 0].min()) < 1e-12 if column.any() else column
    assert column.sum() >= 10, "expected a full radial column of cells at mid-length"
    r = np.hypot(centres[column, 1], centres[column, 2])
    radius = scene["capillary"]["radius_um"] * 1e-6
    mean_u = layout.flow_rate(scene) / (math.pi * radius**2)
    parabola = 2 * mean_u * (1 - (r / radius) ** 2)
    ux = u[column, 0]
    rel_l2 = np.linalg.norm(ux - parabola) / np.linalg.norm(parabola)
    assert rel_l2 < 0.01
    assert np.abs(u[column, 1:]).max() < 1e-3 * mean_u, "flow must be axial"
