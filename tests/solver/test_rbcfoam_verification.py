"""Verification of rbcFoam against exact answers: balanced forces, relaxation, the parachute.

Each case is small (seconds to a few minutes on 2 cores); the convergence studies behind the
chosen meshes are in benchmarks/ and docs/validation/verification.md.
"""

from __future__ import annotations

import math
import shutil

import numpy as np
import pytest

from foamrbc.case import make_case
from foamrbc.cli import main as cli
from foamrbc.foam import build, run_program
from foamrbc.foam.build import built_env
from foamrbc.foam.fields import read_internal_field
from foamrbc.scene.layout import UM, flow_rate
from foamrbc.post import load
from foamrbc.scene import load_scene, resolve
from foamrbc.verification.relaxation import write_stretched_cell
from foamrbc.verification.sphere import measure_at_rest, write_prestressed_sphere
from foamrbc.case.rbc_case import RbcCase

pytestmark = [pytest.mark.openfoam, pytest.mark.build,
              pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")]


@pytest.fixture(scope="module", autouse=True)
def solver():
    build(progress=lambda *_: None)


def test_prestressed_sphere_at_rest_balances_pressure_and_elastic_force(tmp_path):
    # 2 µm sphere, membrane stretched 5 % against its reference, quiescent plasma, one step.
    # Six layers across the 200 nm membrane: with three the jump is still within 0.7 % but the
    # spurious velocity is 4e-3 T/mu; the layer convergence (docs/validation/verification.md) goes 0.41 % -> 0.05 %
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


def test_stretched_cell_relaxes_to_its_reference_shape_keeping_its_volume(tmp_path):
    # the seed cell stretched 20 % axially (L/D 0.430 against the resting 0.327) in a closed 6 um
    # tube of quiescent plasma, volume *not* restored (conserveVolume no). Measured relaxation: the
    # L/D excess decays with a time constant of ~10-15 ms (membrane and cytosol viscosity 8 mPa s
    # over G0 h = 11.3 uN/m); at 50 ms it is ~0.6 % (docs/validation/verification.md)
    cell = write_stretched_cell(tmp_path / "relax", stretch=1.2, dt=2e-4, end=0.05)
    _set_control(cell.case, "maxDeltaT", 5e-3)
    run_program("rbcFoam", cell.case, env=built_env())
    rows = _steps(cell.case)
    ratios = [float(r["aspect_ratio_0"]) for r in rows]
    # the criterion: back to the reference shape within 1 % in L/D ...
    assert ratios[-1] == pytest.approx(cell.reference_aspect_ratio, rel=0.01)
    # ... approached from above, without overshooting the reference
    assert ratios[0] > ratios[-1]
    assert min(ratios) > cell.reference_aspect_ratio * 0.99
    # and the enclosed volume within 0.1 % of the initial one at every step
    v0 = float((cell.case / "constant" / "redCellVolumes0").read_text().split("(")[-1].split(")")[0])
    volumes = [float(r["volume_m3_0"]) for r in rows]
    assert max(abs(v / v0 - 1) for v in volumes) < 1e-3
    assert all(float(r["volume_correction_0"]) == 0 for r in rows)


def _steps(case):
    return RbcCase(case).steps()


def _set_control(case, key, value):
    control = RbcCase(case).control_dict
    assert key in control, key
    control[key] = value


def test_seed_cell_in_a_straight_capillary_forms_a_parachute(tmp_path):
    # cases/parachute.yaml on its coarse level (0.7 um plasma cells, steps up to 2 ms), 60 ms. The
    # mesh motion before commit 598fb27 folded the mesh at the start-up and remeshed; the present one
    # wears it smoothly through the parachute's forming (docs/decisions/mesh-motion.md). The mesh and
    # step convergence (0.7/0.5 um, 2/1 ms) is benchmarks/rbcfoam_parachute_convergence.py's.
    raw = load_scene("parachute")
    base_dir = raw.pop("_base_dir", None)
    raw["mesh"]["size_um"] = 0.7
    raw["time"].update({"end_s": 0.06, "max_dt_s": 2e-3, "write_interval_s": 0.02})
    scene = resolve(raw, base_dir=base_dir)
    case = tmp_path / "parachute"
    make_case(scene, case, progress=lambda *_: None)
    assert cli(["run", str(case)]) == 0
    rows = _steps(case)
    last = rows[-1]
    assert float(last["time_s"]) == pytest.approx(0.06)
    assert (case / "0.06" / "U").is_file()  # the final state is kept (0.06 / 0.02 is not 3.0)
    # no remesh needed: the worst face stays below the limit; any remesh would be logged and its
    # old mesh kept (remeshing itself: tests/solver/test_remesh*.py)
    remeshes = RbcCase(case).remesh_count()
    assert remeshes == len(list((case / "history").glob("remesh-*")))
    assert max(float(r["max_non_orthogonality_deg"]) for r in rows) < scene["quality"]["max_non_orthogonality_deg"]
    results = load(case)
    assert len(results.remesh_events) == remeshes and results.n_steps == len(rows)
    # the window for the steady parachute (the seed reports 0.55) ...
    ratio = float(last["aspect_ratio_0"])
    assert 0.4 < ratio < 0.8
    # ... reached and steady: over the last 10 ms L/D moves by less than 1 % (measured 0.38 %,
    # 0.6270 -> 0.6294; the relaxation case's slow shape modes have time constants of 10-25 ms, so
    # the approach is not over, but it is slow). Before the membrane cells kept their volume and the
    # remesh kept the band, each remesh moved L/D by up to 1 % and this did not hold.
    def aspect_at(t):
        return float(min(rows, key=lambda r: abs(float(r["time_s"]) - t))["aspect_ratio_0"])

    assert abs(aspect_at(0.06) / aspect_at(0.05) - 1) < 0.01
    # the cell runs ahead of the mean plasma velocity Q / (pi R^2)
    radius = scene["capillary"]["radius_um"] * UM
    assert float(last["velocity_x_m_s_0"]) > flow_rate(scene) / (math.pi * radius**2)
    # the volume is restored each step by a dilation (conserveVolume yes); the restoring factor stays
    # below 1e-3 per step, remeshes included, so the shape is not being inflated or crushed
    # (measured 4.2e-4 at most, 0.39 % net over the run)
    assert max(abs(float(r["volume_correction_0"])) for r in rows) < 1e-3


def _fluid_membrane_poiseuille_error(root, size_um: float) -> float:
    """Relative L2 error of U_x against the parabola within 4 um of a fluid-like cell (one step)."""
    raw = load_scene("smoke")
    base_dir = raw.pop("_base_dir", None)
    raw["fluid"]["cytosol_viscosity_Pa_s"] = raw["fluid"]["plasma_viscosity_Pa_s"]
    raw["membrane"].update({"shear_modulus_Pa": 56.5e-6, "yeoh_C_Pa": 0.0})
    raw["mesh"]["size_um"] = size_um
    raw["time"].update({"end_s": 1e-4, "dt_s": 1e-4, "max_dt_s": 1e-4, "write_interval_s": 1e-4})
    scene = resolve(raw, base_dir=base_dir)
    case = root / f"fluid-membrane-{size_um:g}"
    make_case(scene, case, progress=lambda *_: None)
    run_program("rbcFoam", case, env=built_env())
    run_program("postProcess", case, ["-func", "writeCellCentres", "-latestTime"], env=built_env())
    last = RbcCase(case).latest_time()
    centres = read_internal_field(last / "C")
    u = read_internal_field(last / "U", n_cells=len(centres))
    radius = scene["capillary"]["radius_um"] * UM
    u_mean = flow_rate(scene) / (math.pi * radius**2)
    exact = 2 * u_mean * (1 - (np.hypot(centres[:, 1], centres[:, 2]) / radius) ** 2)
    near = np.abs(centres[:, 0]) < 4 * UM
    return float(np.linalg.norm(u[near, 0] - exact[near]) / np.linalg.norm(exact[near]))


def test_fluid_like_membrane_leaves_the_poiseuille_parabola(tmp_path):
    # the smoke geometry (R = 3 um, a 2 um cell) with equal viscosities everywhere and a membrane a
    # million times softer than the seed's: one step of rbcFoam must be plain Poiseuille flow
    # through the whole domain, cell included. Measured: relative L2 error 0.98 % at 0.6 um cells,
    # 0.61 % at 0.3 um (the largest local errors, 5 % and 1.7 % of the mean velocity, sit in the
    # unstructured cells next to the axis)
    coarse = _fluid_membrane_poiseuille_error(tmp_path, 0.6)
    fine = _fluid_membrane_poiseuille_error(tmp_path, 0.3)
    # the 1 %, on the finer mesh; and the error falls with the mesh size
    assert fine < 0.01
    assert fine < 0.8 * coarse
