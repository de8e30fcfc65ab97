"""Verification of rbcFoam against exact answers: balanced forces, relaxation, the parachute.

Each case is small (seconds to a few minutes on 2 cores); the convergence studies behind the
chosen meshes are in benchmarks/ and docs/rbcFoam.md.
"""

from __future__ import annotations

import shutil

import pytest

from foamrbc.foam import build, run_program
from foamrbc.foam.build import built_env
from foamrbc.verification.sphere import measure_at_rest, write_prestressed_sphere

pytestmark = [pytest.mark.openfoam, pytest.mark.build,
              pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")]


@pytest.fixture(scope="module", autouse=True)
def solver():
    build(progress=lambda *_: None)


def test_prestressed_sphere_at_rest_balances_pressure_and_elastic_force(tmp_path):
    # 2 µm sphere, membrane stretched 5 % against its reference, quiescent plasma, one step.
    # Six layers across the 200 nm membrane: with three the jump is still within 0.7 % but the
    # spurious velocity is 4e-3 T/mu; the layer convergence (docs/rbcFoam.md) goes 0.41 % -> 0.05 %
    sphere = write_prestressed_sphere(tmp_path / "sphere", membrane_layers=6)
    run_program("rbcFoam", sphere.case, env=built_env())
    rest = measure_at_rest(sphere)
    # the criteria: the thick-shell jump within 1 %, flow below 1e-3 of T / mu
    assert rest.pressure_jump == pytest.approx(sphere.pressure_jump(), rel=0.01)
    assert rest.max_velocity < 1e-3 * sphere.relaxation_speed()
    # and the jump is the thick shell's, not the thin-shell 2T/R it approaches (they differ by 5 %
    # here, so a 1 % match tells the two apart)
    thin = 2 * sphere.tension() / sphere.radius
    assert abs(sphere.pressure_jump() / thin - 1) > 0.03
