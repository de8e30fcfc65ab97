"""results.h5: the writer, the sync with rbcFoam's steps.csv, the reader, and surviving kills.

Most tests use a synthetic steps.csv next to a real make-case mesh (gmsh, no
OpenFOAM needed); the last one kills a real rbcFoam run mid-way.
"""

from __future__ import annotations

import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from foamrbc.errors import FoamrbcError
from foamrbc.post import load
from foamrbc.post.case_mesh import mesh_at
from foamrbc.post.membrane_profile import outer_membrane_profile
from foamrbc.post.results import ResultsWriter, _transaction, results_path, sync_from_steps_csv
from foamrbc.post.schema import split_column, units_of
from foamrbc.case.steps import read_steps_csv, steps_csv_path
from foamrbc.scene import load_scene
from foamrbc.case.rbc_case import RbcCase

HEADER = ("time_s,dt_s,p_inlet_Pa,p_outlet_Pa,flow_rate_m3_s,resistance_Pa_s_m3,max_non_orthogonality_deg,"
          "max_skewness,outer_iterations,velocity_change,pressure_residual,momentum_residual,wall_time_s,centroid_x_m_0,"
          "velocity_x_m_s_0,length_m_0,diameter_m_0,aspect_ratio_0,volume_m3_0,area_m2_0")
N_COLUMNS = len(HEADER.split(","))


def step_line(i: int, dt: float = 2e-6, t0: float = 0.0) -> str:
    """A steps.csv line whose every value is a known function of the step number."""
    t = t0 + (i + 1) * dt
    values = [t, dt, 0.0, -20.0 - i, 2.8e-14, 7e14 + i, 34.0 + 0.01 * i, 0.67, 23, 1e-6, 5e-6, 2e-7, 0.4 * (i + 1),
              1.5e-3 * t, 1.5e-3, 1.307e-6, 4e-6, 0.32675, 1.3437e-17, 3.5e-11]
    return ",".join(repr(float(v)) for v in values)


def write_csv(case: Path, lines: list[str], partial: str = "") -> None:
    path = steps_csv_path(case)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join([HEADER, *lines]) + "\n" + partial)


def test_units_come_from_the_names():
    assert units_of("time_s") == "s"
    assert units_of("velocity_x_m_s") == "m s^-1"
    assert units_of("flow_rate_m3_s") == "m^3 s^-1"
    assert units_of("resistance_Pa_s_m3") == "Pa s m^-3"
    assert units_of("max_non_orthogonality_deg") == "deg"
    assert units_of("max_skewness") == "1"
    assert units_of("aspect_ratio") == "1"
    assert units_of("o2_wall_inflow_mol_s") == "mol s^-1"
    assert units_of("o2_content_mol") == "mol"
    assert units_of("po2_Pa") == "Pa"
    assert units_of("so2") == "1"
    assert split_column("velocity_x_m_s_12") == ("velocity_x_m_s", 12)
    assert split_column("wall_time_s") == ("wall_time_s", None)


def test_steps_csv_line_being_written_is_not_a_step(tmp_path):
    write_csv(tmp_path, [step_line(i) for i in range(3)], partial=step_line(3)[:40])
    header, rows = read_steps_csv(steps_csv_path(tmp_path))
    assert len(header) == N_COLUMNS and len(rows) == 3
    # A complete-looking last line without its newline is still being written
    write_csv(tmp_path, [step_line(i) for i in range(3)], partial=step_line(3))
    assert len(read_steps_csv(steps_csv_path(tmp_path))[1]) == 3


def test_sync_mirrors_steps_csv_and_appends_only_new_rows(case):
    write_csv(case, [step_line(i) for i in range(3)])
    assert sync_from_steps_csv(case)["steps"] == 3
    write_csv(case, [step_line(i) for i in range(5)], partial="1.2e-05,2e-06,0")
    assert sync_from_steps_csv(case)["steps"] == 2
    res = load(case)
    _, rows = read_steps_csv(steps_csv_path(case))
    table = np.array(rows)
    header = HEADER.split(",")
    assert res.n_steps == 5 and res.n_cells == 1
    for j, column in enumerate(header):
        name, k = split_column(column)
        stored = res.steps[name] if k is None else res.cells[name][:, k]
        np.testing.assert_array_equal(stored, table[:, j], err_msg=column)
    assert res.units["p_inlet_Pa"] == "Pa" and res.units["centroid_x_m"] == "m"
    assert res.scene["scene"] == "smoke"
    assert set(res.versions) >= {"foamrbc", "openfoam", "solver_build_hash"}


def test_sync_is_idempotent_and_writes_nothing_when_nothing_changed(case):
    write_csv(case, [step_line(i) for i in range(4)])
    sync_from_steps_csv(case)
    before = results_path(case).stat()
    assert sync_from_steps_csv(case) == {"steps": 0, "profiles": 0}
    after = results_path(case).stat()
    assert (before.st_ino, before.st_mtime_ns) == (after.st_ino, after.st_mtime_ns)
    assert load(case).n_steps == 4


def test_restart_from_an_earlier_time_replaces_the_later_steps(case):
    write_csv(case, [step_line(i) for i in range(6)])  # t = 2 .. 12 us
    sync_from_steps_csv(case)
    # rbcFoam restarted from t = 6 us keeps lines up to it, then writes steps with another dt
    write_csv(case, [step_line(i) for i in range(3)] + [step_line(i, dt=1e-6, t0=6e-6) for i in range(2)])
    sync_from_steps_csv(case)
    np.testing.assert_allclose(load(case).time_s, [2e-6, 4e-6, 6e-6, 7e-6, 8e-6], rtol=1e-12)


def test_membrane_profile_of_the_initial_mesh(smoke_mesh_case):
    scene = load_scene(smoke_mesh_case / "scene.yaml")
    profile = outer_membrane_profile(mesh_at(smoke_mesh_case, None), 0)
    x, r = profile[:, 0], profile[:, 1]
    # From the rear axis point round the rim to the front axis point
    assert r[0] == pytest.approx(0, abs=1e-12) and r[-1] == pytest.approx(0, abs=1e-12)
    assert x[0] < x[-1]
    assert r.max() == pytest.approx(scene["cells"]["radius_um"] * 1e-6, rel=1e-6)
    # Consecutive points are neighbours on the contour: no jumps across the cell
    steps = np.hypot(np.diff(x), np.diff(r))
    assert steps.max() < 0.2 * r.max()


def test_sync_stores_profiles_of_written_times_once(case):
    write_csv(case, [step_line(i) for i in range(2)])
    assert sync_from_steps_csv(case)["profiles"] == 1  # time 0: the initial mesh
    later = case / "4e-06"
    (later / "polyMesh").mkdir(parents=True)
    points = (case / "constant" / "polyMesh" / "points").read_text()
    (later / "polyMesh" / "points").write_text(points[: len(points) // 2])  # being written
    assert sync_from_steps_csv(case)["profiles"] == 0
    (later / "polyMesh" / "points").write_text(points)
    assert sync_from_steps_csv(case)["profiles"] == 1
    assert [p.source for p in load(case).profiles] == ["0", "4e-06"]


def test_writer_api_optional_series_profiles_and_remesh_events(case):
    with ResultsWriter(case, versions={"foamrbc": "test", "openfoam": "v1912", "solver_build_hash": "abc"}) as w:
        w.append_steps([{"time_s": 1e-6, "centroid_x_m_0": 1e-8}, {"time_s": 2e-6, "centroid_x_m_0": 2e-8}])
        # The camera and oxygen appear later: earlier steps have NaN, nothing made up
        w.append_steps([{"time_s": 3e-6, "centroid_x_m_0": 3e-8, "camera_position_m": 5e-8,
                         "oxygen_saturation_0": 0.7, "oxygen_saturation_1": 0.6}])
        w.add_profiles(3e-6, [(np.array([0.0, 1e-6]), np.array([0.0, 2e-6]))])
        w.add_remesh_event(3e-6, "max non-orthogonality 71 > 70")
    res = load(case)
    assert res.versions["solver_build_hash"] == "abc"
    assert res.n_steps == 3 and res.n_cells == 2
    np.testing.assert_array_equal(res.steps["camera_position_m"][:2], [np.nan, np.nan])
    assert res.steps["camera_position_m"][2] == 5e-8 and res.units["camera_position_m"] == "m"
    np.testing.assert_array_equal(res.cells["oxygen_saturation"][2], [0.7, 0.6])
    assert np.isnan(res.cells["centroid_x_m"][2, 1])
    assert res.profiles[0].cells[0].shape == (2, 2)
    assert res.remesh_events == [(3e-6, "max non-orthogonality 71 > 70")]
    with pytest.raises(ValueError):
        ResultsWriter(case).append_steps([{"time_s": 5e-6}, {"time_s": 4e-6}])


def test_failed_transaction_leaves_the_previous_file(case):
    write_csv(case, [step_line(i) for i in range(3)])
    sync_from_steps_csv(case)
    with pytest.raises(RuntimeError):
        with _transaction(results_path(case)) as f:
            f["steps"].attrs["n_steps"] = 0
            raise RuntimeError("killed here")
    assert load(case).n_steps == 3
    assert not results_path(case).with_name("results.h5.writing").exists()


def test_load_refuses_a_case_without_results(tmp_path):
    with pytest.raises(FoamrbcError, match=str(tmp_path)):
        load(tmp_path)


WRITER = textwrap.dedent("""
    import sys
    from foamrbc.post.results import ResultsWriter
    w = ResultsWriter(sys.argv[1], versions={"foamrbc": "test"})
    i = 0
    while True:
        t = (i + 1) * 1e-6
        w.append_steps([{"time_s": t, "centroid_x_m_0": 2 * t, "volume_m3_0": 3 * t, "p_inlet_Pa": 4 * t}])
        i += 1
""")


def test_writer_killed_at_any_moment_leaves_a_consistent_file(case):
    """kill -9 the Python process that writes, while it writes as fast as it can."""
    proc = subprocess.Popen([sys.executable, "-c", WRITER, str(case)])
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if results_path(case).exists() and load(case).n_steps >= 30:
                break
            assert proc.poll() is None, "the writer died by itself"
            time.sleep(0.05)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    res = load(case)
    assert res.n_steps >= 30
    t = res.time_s
    np.testing.assert_allclose(t, (np.arange(res.n_steps) + 1) * 1e-6, rtol=1e-12)
    np.testing.assert_allclose(res.cells["centroid_x_m"][:, 0], 2 * t, rtol=1e-12)
    np.testing.assert_allclose(res.cells["volume_m3"][:, 0], 3 * t, rtol=1e-12)
    np.testing.assert_allclose(res.steps["p_inlet_Pa"], 4 * t, rtol=1e-12)
    # ... and the file is still one a writer can go on with
    ResultsWriter(case).append_steps([{"time_s": 1.0}])
    assert load(case).n_steps == res.n_steps + 1


# -- with OpenFOAM: a real rbcFoam run killed mid-way ---------------------------------------

needs_openfoam = pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")


def short_smoke_run(case: Path, end_time_s: float) -> None:
    """Tiny steps (rbcFoam is stable only below ~4e-6 s today), outputs every 5 steps."""
    rbc = RbcCase(case)
    control = rbc.control_dict
    for key, value in {"deltaT": 2e-6, "endTime": end_time_s, "adjustTimeStep": False,
                       "writeInterval": 1e-5, "writeControl": "adjustableRunTime"}.items():
        control[key] = value
    # The outer iterations of the current rbcFoam converge on the smoke mesh with
    # consistent SIMPLEC and several inner Stokes iterations (documented RBC controls)
    rbc.set_rbc_controls({"consistent": True, "nInnerCorrectors": 5})


@pytest.mark.openfoam
@pytest.mark.build
@needs_openfoam
def test_killed_rbcfoam_run_keeps_every_completed_step(case):
    from foamrbc.foam import build
    from foamrbc.foam.build import built_env

    build(progress=lambda *a: None)
    short_smoke_run(case, end_time_s=2e-4)
    log = open(case / "log.rbcFoam", "w")
    proc = subprocess.Popen(["rbcFoam", "-case", str(case)], env=built_env(), stdout=log, stderr=subprocess.STDOUT)
    try:
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline and proc.poll() is None:
            sync_from_steps_csv(case)  # as the run loop does while the solver runs
            if len(read_steps_csv(steps_csv_path(case))[1]) >= 6:
                break
            time.sleep(0.2)
        assert proc.poll() is None, f"rbcFoam stopped before it could be killed:\n{(case / 'log.rbcFoam').read_text()[-2000:]}"
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        log.close()
    sync_from_steps_csv(case)
    with h5py.File(results_path(case), "r") as f:  # opens: not corrupt
        assert f.attrs["schema"] == "foamrbc-results"
    header, rows = read_steps_csv(steps_csv_path(case))
    res = load(case)
    assert len(rows) >= 6 and res.n_steps == len(rows)
    table = np.array(rows)
    for j, column in enumerate(header):
        name, k = split_column(column)
        stored = res.steps[name] if k is None else res.cells[name][:, k]
        np.testing.assert_array_equal(stored, table[:, j], err_msg=column)
    assert all(np.isfinite(res.cells["centroid_x_m"][:, 0]))
    # the membrane profile at 1e-5 s (the first output) is stored; later ones when written
    assert res.profiles[0].time_s == 0 and any(p.source == "1e-05" for p in res.profiles)


def test_every_remesh_of_a_run_is_in_results_h5_across_restarts_and_a_resume(case):
    """results.h5's remesh events mirror remeshes.csv: a transit's remeshes (here four), the
    restarts from each remesh time (steps.csv rewritten from there, as rbcFoam does) and a resume
    from an earlier written time after a kill lose none of them (capillary-1 kept 2 of its 11)."""
    from foamrbc.case.rbc_case import RbcCase, RemeshRecord

    rbc, lines = RbcCase(case), []
    for n, at_step in enumerate((5, 9, 14, 20), start=1):
        lines += [step_line(i) for i in range(len(lines), at_step)]
        write_csv(case, lines)
        sync_from_steps_csv(case)
        t = (at_step) * 2e-6
        rbc.record_remesh(RemeshRecord(t, 2000, 2010 + n, 0.5, f"history/remesh-{n}", False,
                                       f"mesh quality: max non-orthogonality 70.{n} (limit 70)"))
        lines = lines[:at_step - 1]  # the restart rewrites steps.csv from the remesh time
        write_csv(case, lines)
        sync_from_steps_csv(case)
    lines += [step_line(i) for i in range(len(lines), 30)]
    write_csv(case, lines)
    sync_from_steps_csv(case)
    # killed; the resume starts from an earlier written time than the last step
    write_csv(case, lines[:24])
    sync_from_steps_csv(case)
    write_csv(case, lines[:24] + [step_line(i, t0=-1e-9) for i in range(24, 28)])  # steps of another length
    sync_from_steps_csv(case)

    events = load(case).remesh_events
    assert events == [(r.time_s, r.reason) for r in rbc.remeshes()]
    assert len(events) == 4 and [round(t / 2e-6) for t, _ in events] == [5, 9, 14, 20]
    assert load(case).n_steps == 28
