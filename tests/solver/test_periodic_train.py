"""A periodic train (physics.frame: periodic): one period of an endless train of cells in a tube.

The window's ends are one cyclic pair (the outlet meshed as the inlet's image) and rbcFoam holds
the flow rate with the mean pressure gradient G. Checked here, on the smoke cell (radius 2 um) in a
3 um tube, one cell per 8 um:

* the mesh: outlet nodes are the inlet's translated by the period, and OpenFOAM's own checkMesh
  couples the pair ("Coupled point location match");
* the flow rate is held to 1e-6 at every step (rbcFoam's flowRateTolerance is 1e-8);
* the train becomes steady: eta_app/mu changes by less than 1e-3 over the last 10 % of the run;
* a period cut around two cells is the same train as one around one: eta_app/mu, U_cell/U_mean
  and L/D agree within 1 % (measured: 0.34 %, 0.19 % and 0.47 % at 0.03 s; the two meshes differ,
  so this is their discretisation difference);
* the Fåhræus ratio H_T/H_D is U_mean/U_cell, from the hematocrits' own definitions;
* cells a tube radius apart do not feel each other: two cells per 16 um started 11 and 5 um apart
  (cells.offsets_um) give the evenly spaced train's eta_app/mu, U_cell/U_mean and L/D within 1 %
  (measured: 0.43 %, 0.22 %, 0.04 % at 0.03 s; closer cells form a bound pair:
  benchmarks/train_uneven_start.py, docs/validation/verification.md).
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from foamrbc.case import make_case
from foamrbc.cli import main as cli
from foamrbc.foam import build
from foamrbc.geometry.capillary import ConstantProfile
from foamrbc.geometry.cells import rbc_shape
from foamrbc.mesh.meridian import mesh_meridian
from foamrbc.post import load
from foamrbc.post.summary import case_summary
from foamrbc.post.train import train_series
from foamrbc.scene import resolve

from test_mesh import check_mesh, write_case  # the mesh tests' minimal case and checkMesh

pytestmark = [pytest.mark.openfoam, pytest.mark.build,
              pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")]

UM = 1e-6


def train_scene(count: int, end_s: float = 0.03, offsets_um: list | None = None, **membrane) -> dict:
    return resolve({
        "scene": f"train-{count}",
        "physics": {"frame": "periodic"},
        "capillary": {"profile": "constant", "radius_um": 3.0},
        "cells": {"count": count, "radius_um": 2.0, "spacing_um": 8.0, "mean_position_um": 0.0,
                  "offsets_um": offsets_um},
        "membrane": membrane,
        "mesh": {"size_um": 0.6},
        "time": {"end_s": end_s, "dt_s": 1e-4, "max_dt_s": 1e-3, "write_interval_s": end_s},
    })


@pytest.fixture(scope="module")
def trains(tmp_path_factory):
    """The train with one and with two cells per period (evenly spaced, or shifted by the
    offsets), run once each for the tests below."""
    runs = {}

    def get(count, offsets_um=None):
        key = (count, tuple(offsets_um or ()))
        if key not in runs:
            build(progress=lambda *_: None)
            case = tmp_path_factory.mktemp(f"train{count}") / "case"
            make_case(train_scene(count, offsets_um=offsets_um), case, progress=lambda *_: None)
            assert cli(["run", str(case)]) == 0
            runs[key] = load(case)
        return runs[key]

    return get


def test_the_periodic_mesh_is_one_cyclic_pair(tmp_path):
    shape = rbc_shape("seed", radius=2 * UM)
    mesh = mesh_meridian(ConstantProfile(3 * UM), [(shape, 0.0)], -4 * UM, 4 * UM, size=0.6 * UM,
                         periodic=True)
    inlet = np.unique(mesh.boundary["inlet"])
    outlet = np.unique(mesh.boundary["outlet"])
    assert np.all(mesh.points[inlet, 0] == -4 * UM) and np.all(mesh.points[outlet, 0] == 4 * UM)
    assert np.array_equal(np.sort(mesh.points[inlet, 1]), np.sort(mesh.points[outlet, 1]))

    from foamrbc.mesh.polymesh import write_wedge_polymesh

    write_case(tmp_path, mesh)
    write_wedge_polymesh(mesh, tmp_path / "constant" / "polyMesh", 5.0, periodic=True)
    boundary = (tmp_path / "constant" / "polyMesh" / "boundary").read_text()
    assert boundary.count("type            cyclic;") == 2
    report = check_mesh(tmp_path)
    assert "Coupled point location match" in report and "Mesh OK." in report, report[-2000:]


def test_the_flow_rate_is_held_and_the_train_becomes_steady(trains):
    results = trains(1)
    scene = results.scene
    series = train_series(results)
    q = np.asarray(results.steps["flow_rate_m3_s"])
    target = np.pi * (8.5 * UM) ** 2 / 4 * 5e-4
    assert np.max(np.abs(q / target - 1)) < 1e-6
    assert np.max(np.abs(series["flow_rate_error"])) < 1e-6
    # results.h5 holds the bulk quantities the summary and the report use, step by step
    for name in ("tube_hematocrit", "discharge_hematocrit", "fahraeus_ratio", "apparent_viscosity_ratio"):
        assert np.array_equal(results.steps[name], series[name]), name
    summary = case_summary(results)
    assert summary["apparent_viscosity_change_last_10pc"] < 1e-3
    # a cell in the tube raises the pressure gradient Q needs: eta_app/mu > 1
    assert summary["apparent_viscosity_ratio"] > 1.0
    # the period's pressure drop is G L: the resistance from the pressures is eta_app/mu times
    # Poiseuille's over the same length
    assert summary["relative_excess_resistance"] == pytest.approx(summary["apparent_viscosity_ratio"] - 1,
                                                                  rel=1e-6)
    # H_T/H_D = U_mean/U_cell for one cell per period
    u_mean = q[-1] / (np.pi * (scene["capillary"]["radius_um"] * UM) ** 2)
    u_cell = float(results.cells["velocity_x_m_s"][-1, 0])
    assert summary["fahraeus_ratio"] == pytest.approx(u_mean / u_cell, rel=1e-9)
    assert summary["fahraeus_ratio"] < 1.0  # the cell near the axis outruns the mean


def test_two_cells_per_double_period_are_the_same_train(trains):
    one, two = case_summary(trains(1)), case_summary(trains(2))
    assert two["tube_hematocrit"] == pytest.approx(one["tube_hematocrit"], rel=1e-3)
    for name in ("apparent_viscosity_ratio", "U_cell_over_U_mean", "L_D"):
        assert two[name] == pytest.approx(one[name], rel=0.01), name


def test_cells_a_tube_radius_apart_do_not_feel_each_other(trains):
    # Two cells per 16 um started 11 and 5 um apart (centroids), against the even 8 and 8. A
    # disturbance of Stokes flow in a tube decays along it as exp(-4.47 x / R) (the slowest
    # axisymmetric eigenmode, lambda R = 4.466 + 1.467i): across the ~3 um of plasma the closer
    # pair leaves between its cells (R = 3 um) each cell feels ~1 % of its neighbour's
    # disturbance, so the train is the even one to well within 1 %. (Started 13 and 3 um apart,
    # ~1 um of plasma, the two become a bound pair ~4 um apart, the trailing cell's L/D 3-5 %
    # below the leading one's.)
    even, uneven = trains(2), trains(2, [-1.5, 1.5])
    x = np.asarray(uneven.cells["centroid_x_m"])
    assert x[0, 1] - x[0, 0] == pytest.approx(11 * UM, abs=0.01 * UM)
    assert abs((x[-1, 1] - x[-1, 0]) / UM - 11) < 0.5  # still uneven at the end: what is compared
    one, two = case_summary(even), case_summary(uneven)
    assert two["apparent_viscosity_change_last_10pc"] < 1e-3  # steady
    for name in ("apparent_viscosity_ratio", "U_cell_over_U_mean", "L_D"):
        assert two[name] == pytest.approx(one[name], rel=0.01), name


def test_cells_that_outgrow_the_period_stop_the_run_with_the_reason(tmp_path, capsys):
    # 2.1 um between cells whose steady length is 1.9 um (measured at 8 um spacing): the
    # membrane reaches within the membrane's thickness of the window's ends
    raw = train_scene(1, end_s=0.03)
    raw["cells"]["spacing_um"] = 2.1
    scene = resolve({k: v for k, v in raw.items() if not k.startswith("_")})
    case = tmp_path / "tight"
    make_case(scene, case, progress=lambda *_: None)
    assert cli(["run", str(case)]) == 1
    err = capsys.readouterr().err
    assert "grown as long as their spacing" in err and "cells.tube_hematocrit" in err
    status = (case / "postProcessing" / "rbcFoam" / "status").read_text()
    assert "state outgrown;" in status
    results = load(case)  # what was computed is kept
    assert results.n_steps > 5 and results.time_s[-1] < 0.03


def test_a_rigid_like_train_against_the_rigid_cell_reference(tmp_path):
    """The issue's verification: the smoke cell made rigid-like (G0 x 1000) in its periodic train
    against an independent computation of a rigid cell of the same shape, stock simpleFoam on a
    plasma-only mesh with the cell as a hole (foamrbc.verification.rigid_train, converged to 1e-4
    over 0.4-0.05 um: eta_app/mu 1.0787, U_c/U_mean 1.4591).

    eta_app/mu: within 2 % (the acceptance). Measured: +1.48 % at 0.6 um, +1.22 % at 0.4 um; with
    the cytosol's viscosity set to the plasma's (irrelevant for a rigid cell) +0.06 %, so most of
    it is the viscosity jump at the membrane (docs/validation/verification.md).
    U_c/U_mean: measured -1.87 % at 0.6 um, -2.05 % at 0.4, -1.72 % at 0.25, -1.44 % at 0.15,
    -1.62 % at 0.1 um: a difference the mesh does not take away, source not found
    (docs/validation/verification.md). Held within 2.5 % on this 0.6 um mesh as a guard, not a
    tolerance from the physics."""
    from foamrbc.verification.rigid_train import geometry_train

    reference = geometry_train("small", 0.4 * UM, tmp_path / "reference")
    scene = train_scene(1, end_s=5e-4, shear_modulus_Pa=56500.0, yeoh_C_Pa=1883.0)
    raw = {k: v for k, v in scene.items() if not k.startswith("_")}
    raw["time"].update({"dt_s": 5e-6, "max_dt_s": 1e-5, "write_interval_s": 5e-4})
    case = tmp_path / "rigid-like"
    make_case(resolve(raw), case, progress=lambda *_: None)
    assert cli(["run", str(case)]) == 0
    results = load(case)
    steady = results.time_s >= results.time_s[-1] / 2  # the elastic transient is ~1 us
    eta = float(np.mean(train_series(results)["apparent_viscosity_ratio"][steady]))
    q = np.asarray(results.steps["flow_rate_m3_s"])[steady]
    u_ratio = float(np.mean(results.cells["velocity_x_m_s"][steady, 0] / (q / (np.pi * (3 * UM) ** 2))))
    assert eta == pytest.approx(reference.eta_app_ratio, rel=0.02)
    assert u_ratio == pytest.approx(reference.cell_velocity / reference.mean_velocity, rel=0.025)


def test_a_stretched_start_puts_a_train_in_a_tube_narrower_than_the_cell(tmp_path):
    """cells.initial_stretch 2.1: the smoke cell (radius 2 um) starts in a 1.7 um tube stretched
    axially x2.1 and radially /sqrt(2.1), an isochoric map, with its resting shape as the
    membrane's reference (constant/pointReference). Checked against the map itself: the reference
    of every membrane point is its resting position, the starting volume is the resting one, and
    rbcFoam takes the stretched start (F = diag(2.1, 1/sqrt(2.1), ...)) without folding."""
    from foamrbc.geometry.cells import rbc_shape
    from foamrbc.mesh.measure import read_points, read_polymesh, zone_points

    raw = train_scene(1, end_s=2e-3)
    raw = {k: v for k, v in raw.items() if not k.startswith("_")}
    raw["capillary"]["radius_um"] = 1.7
    raw["cells"].update({"initial_stretch": 2.1, "spacing_um": 12.0})
    raw["flow"]["reference_diameter_um"] = 3.4
    raw["time"].update({"dt_s": 2e-5, "max_dt_s": 1e-4, "write_interval_s": 2e-3})
    case = tmp_path / "stretched"
    make_case(resolve(raw), case, progress=lambda *_: None)
    mesh = read_polymesh(case / "constant" / "polyMesh")
    reference = read_points(case / "constant" / "pointReference")
    membrane = zone_points(mesh, "membrane_0")
    rest = rbc_shape("seed", radius=2 * UM)
    r_start = np.hypot(mesh.points[membrane, 1], mesh.points[membrane, 2])
    r_rest = np.hypot(reference[membrane, 1], reference[membrane, 2])
    assert r_start.max() == pytest.approx(2 * UM / np.sqrt(2.1), rel=1e-3, abs=0)
    assert r_rest.max() == pytest.approx(2 * UM, rel=1e-3, abs=0)
    assert np.ptp(reference[membrane, 0]) == pytest.approx(rest.thickness_max(), rel=1e-2, abs=0)
    assert cli(["run", str(case)]) == 0
    results = load(case)
    volume = results.cells["volume_m3"][:, 0]
    assert volume[0] == pytest.approx(rest.volume(), rel=5e-3, abs=0)  # the polygon's volume
    first_ld = results.cells["aspect_ratio"][0, 0]
    assert first_ld == pytest.approx(rest.thickness_max() * 2.1 / (rest.diameter / np.sqrt(2.1)), rel=0.02)
    assert results.n_steps >= 10 and np.all(np.isfinite(results.cells["aspect_ratio"][:, 0]))
