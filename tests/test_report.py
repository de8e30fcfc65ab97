"""`foamrbc report`: figures carry the stored numbers, renders put the cell where it is, headless.

The renders and figures are checked on images, never on how long they took.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
from matplotlib.image import imread
from scipy.ndimage import binary_erosion

from foamrbc.cli import main as cli_main
from foamrbc.errors import FoamrbcError
from foamrbc.post import load, plots
from foamrbc.post.case_mesh import mesh_at
from foamrbc.post.derived import derive
from foamrbc.post.membrane_profile import outer_membrane_profile
from foamrbc.post.renders import SideView, membrane_coloured, render_cells
from foamrbc.post.report import write_report
from foamrbc.post.results import sync_from_steps_csv
from foamrbc.scene import load_scene
from test_results import short_smoke_run, step_line, write_csv

#: a PNG whose pixel standard deviation (0..1 scale) is below this is blank
BLANK_STD = 0.02


# -- refusing ------------------------------------------------------------------------------


def test_report_refuses_a_case_with_no_results(case, capsys):
    with pytest.raises(FoamrbcError, match=re.escape(str(case)) + ".*no results"):
        write_report([case])
    assert cli_main(["report", str(case)]) == 1
    assert str(case) in capsys.readouterr().err
    assert not (case / "report").exists()


def test_report_refuses_a_missing_case_and_one_without_a_completed_step(case, tmp_path):
    with pytest.raises(FoamrbcError, match="no such case"):
        write_report([tmp_path / "nowhere"])
    write_csv(case, [])  # the solver started and diverged in its first step
    with pytest.raises(FoamrbcError, match="no completed time step"):
        write_report([case])


# -- renders ---------------------------------------------------------------------------------


def outer_radius(profile: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Largest r of the contour at each x (NaN outside its extent)."""
    out = np.full(x.shape, np.nan)
    for (x0, r0), (x1, r1) in zip(profile[:-1], profile[1:]):
        lo, hi = min(x0, x1), max(x0, x1)
        hit = (x >= lo) & (x <= hi) & (hi > lo)
        r = r0 + (r1 - r0) * (x[hit] - x0) / (x1 - x0) if hi > lo else np.empty(0)
        out[hit] = np.fmax(out[hit], r)
    return out


def expected_silhouette(profile: np.ndarray, view: SideView, shape: tuple[int, int]) -> np.ndarray:
    """Pixels with |y| <= R_outer(x): a body of revolution about x seen along -z.

    (Not the meridian section: where a biconcave cell is a ring, the far side
    of the ring fills the view in between.)
    """
    h, w = shape
    metres_per_pixel = 2 * view.half_height_m / h
    x = view.centre_x_m + (np.arange(w) + 0.5 - w / 2) * metres_per_pixel
    y = (h / 2 - (np.arange(h) + 0.5)) * metres_per_pixel
    r_out = outer_radius(profile, x)
    with np.errstate(invalid="ignore"):
        return np.abs(y)[:, None] <= r_out[None, :]


def assert_membrane_where_the_cell_is(profile: np.ndarray, view: SideView, png: Path) -> None:
    image = render_cells([profile], png, side_view=view, window_size=(480, 360))
    seen = membrane_coloured(image)
    expected = expected_silhouette(profile, view, seen.shape)
    # Two pixels of slack at the outline (rasterisation, smooth shading at grazing angles)
    core = binary_erosion(expected, iterations=2)
    outside = binary_erosion(~expected, iterations=2)
    assert core.sum() > 1000
    assert seen[core].mean() > 0.99, "the cell is not membrane-coloured where it is"
    assert seen[outside].sum() == 0, "membrane-coloured pixels where there is no cell"


def test_render_of_a_sphere_off_centre(tmp_path):
    a = 2e-6
    theta = np.linspace(np.pi, 0, 90)
    sphere = np.column_stack([1.5e-6 + a * np.cos(theta), a * np.sin(theta)])
    assert_membrane_where_the_cell_is(sphere, SideView(centre_x_m=0.0, half_height_m=3e-6), tmp_path / "sphere.png")


def test_render_of_the_meshed_seed_cell(smoke_mesh_case, tmp_path):
    """The biconcave seed cell as make-case meshed it: side view of its revolved outer membrane."""
    profile = outer_membrane_profile(mesh_at(smoke_mesh_case, None), 0)
    assert_membrane_where_the_cell_is(profile, SideView(centre_x_m=0.0, half_height_m=2.6e-6), tmp_path / "seed.png")


# -- figures carry the stored numbers ------------------------------------------------------------


def lines_by_gid(fig) -> dict[str, object]:
    return {line.get_gid(): line for ax in fig.axes for line in ax.get_lines() if line.get_gid()}


def assert_velocity_figure_shows_the_stored_numbers(case: Path) -> None:
    res = load(case)
    fig = plots.figure_velocity_vs_position([plots.CaseSeries("c", res, derive(res))])
    line = lines_by_gid(fig)["c|cell_velocity_m_s|cell0"]
    with h5py.File(case / "results.h5", "r") as f:  # read the file directly, not through load()
        n = f["steps"].attrs["n_steps"]
        x = f["steps/cells/centroid_x_m"][:n, 0]
        u = f["steps/cells/velocity_x_m_s"][:n, 0]
    np.testing.assert_allclose(line.get_xdata() / plots.TO_UM, x, rtol=1e-14)
    np.testing.assert_allclose(line.get_ydata() / plots.TO_MM_S, u, rtol=1e-14)


def test_plotted_numbers_are_the_numbers_in_results_h5(case):
    write_csv(case, [step_line(i) for i in range(7)])
    sync_from_steps_csv(case)
    assert_velocity_figure_shows_the_stored_numbers(case)


def test_mean_plasma_velocity_and_poiseuille_resistance_of_a_straight_capillary(case):
    write_csv(case, [step_line(i) for i in range(3)])
    sync_from_steps_csv(case)
    res = load(case)
    d = derive(res)
    scene = res.scene
    r = scene["capillary"]["radius_um"] * 1e-6
    np.testing.assert_allclose(d.mean_plasma_velocity_m_s[:, 0], res.steps["flow_rate_m3_s"] / (np.pi * r**2),
                               rtol=1e-12)
    from foamrbc import layout

    win = layout.window(scene)
    mu = scene["fluid"]["plasma_viscosity_Pa_s"]
    np.testing.assert_allclose(d.poiseuille_resistance_Pa_s_m3, 8 * mu * win.length / (np.pi * r**4), rtol=1e-9)
    np.testing.assert_allclose(d.apparent_resistance_Pa_s_m3,
                               (res.steps["p_inlet_Pa"] - res.steps["p_outlet_Pa"]) / res.steps["flow_rate_m3_s"])


def test_several_cases_share_the_axes(case, tmp_path):
    other = tmp_path / "other"
    shutil.copytree(case, other)
    write_csv(case, [step_line(i) for i in range(4)])
    write_csv(other, [step_line(i, dt=3e-6) for i in range(4)])
    index = write_report([case, other], tmp_path / "both")
    assert index == tmp_path / "both" / "index.html"
    for c in (case, other):
        sync_from_steps_csv(c)
    series = [plots.CaseSeries(c.name, load(c), derive(load(c))) for c in (case, other)]
    fig = plots.figure_position_vs_time(series)
    assert len(fig.axes) == 1 and {"smoke|cell_position_m|cell0", "other|cell_position_m|cell0"} <= set(lines_by_gid(fig))


# -- the whole report ------------------------------------------------------------------------------


def assert_report_images_ok(index: Path) -> list[str]:
    page = index.read_text()
    sources = re.findall(r'<img src="([^"]+)"', page)
    assert sources, "no images in the report"
    for src in sources:
        png = index.parent / src
        assert png.is_file() and png.stat().st_size > 0, src
        assert imread(png)[..., :3].std() > BLANK_STD, f"{src} is blank"
    return sources


def test_report_of_synthetic_steps_builds(case):
    """No OpenFOAM needed: a steps.csv next to a make-case mesh gives figures and renders of t = 0."""
    write_csv(case, [step_line(i) for i in range(5)])
    index = write_report([case])
    assert index == case / "report" / "index.html"
    sources = assert_report_images_ok(index)
    assert {f"figures/{name}.png" for name in ("position_vs_time", "velocity_vs_position",
                                               "aspect_ratio_vs_position", "resistance_vs_position",
                                               "mesh_quality_vs_position", "volume_area_drift")} <= set(sources)
    assert any(s.startswith("renders/smoke/cells_3d_") for s in sources)
    assert "no oxygen in this case" in index.read_text()


needs_openfoam = pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")


@pytest.fixture(scope="module")
def smoke_run(smoke_mesh_case, tmp_path_factory) -> Path:
    from foamrbc.foam import build, run_program
    from foamrbc.foam.build import built_env

    build(progress=lambda *a: None)
    case = tmp_path_factory.mktemp("run") / "smoke"
    shutil.copytree(smoke_mesh_case, case)
    short_smoke_run(case, end_time_s=4e-5)  # 20 steps, outputs every 5
    run_program("rbcFoam", case, env=built_env())
    return case


@pytest.mark.openfoam
@pytest.mark.build
@needs_openfoam
def test_smoke_report_builds_headless(smoke_run):
    # The command as a user runs it, without a display
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    proc = subprocess.run([sys.executable, "-m", "foamrbc.cli", "report", str(smoke_run)], env=env,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    index = smoke_run / "report" / "index.html"
    assert str(index) in proc.stdout
    sources = assert_report_images_ok(index)
    for stem in ("slice_pressure", "slice_velocity", "cells_3d"):
        assert any(s.startswith(f"renders/smoke/{stem}_") for s in sources), stem
    assert "render failed" not in index.read_text()
    res = load(smoke_run)
    assert res.n_steps == 20 and res.run_status["state"] == "finished"
    assert [p.source for p in res.profiles] == ["0", "1e-05", "2e-05", "3e-05", "4e-05"]
    assert_velocity_figure_shows_the_stored_numbers(smoke_run)
