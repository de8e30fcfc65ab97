"""The camera issue's hard cases, each a short run on a coarse mesh (issue 3, item 7).

A narrow constriction, five cells 5 µm apart, four times the seed's flow rate and the seed's 3 µm
bottleneck. Each must complete or stop with a clear reason; none may hang (a subprocess with a
timeout), write NaN, or lose a cell's volume without saying so. rbcFoam restores each cell's
volume every step and reports the correction (``volume_correction_k``): the volume is checked, and
the correction is bounded per step and in total (bounds and measured values in ``_check``).

The runs are short (5-15 ms on 0.7 µm plasma cells, ~1-2 min each): enough for the cells to be
in the hard part (the constrictions start right in front of the cell), not a transit.
"""

from __future__ import annotations

import math
import shutil
import subprocess
import sys

import pytest

from foamrbc.case import make_case
from foamrbc.scene import load_scene, resolve
from foamrbc.case.rbc_case import RbcCase

pytestmark = [pytest.mark.openfoam, pytest.mark.build, pytest.mark.slow,
              pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")]

# generous against the measured 1-3 min per case on 2 loaded cores: a hang, not a slow run
TIMEOUT_S = 1200


def _scene(base: str, **sections):
    raw = load_scene(base)
    base_dir = raw.pop("_base_dir", None)
    for section, values in sections.items():
        raw.setdefault(section, {}).update(values)
    return resolve(raw, base_dir=base_dir)


def _run(tmp_path, scene) -> tuple[subprocess.CompletedProcess, list[dict]]:
    case = tmp_path / scene["scene"]
    make_case(scene, case, progress=lambda *_: None)
    proc = subprocess.run([sys.executable, "-m", "foamrbc.cli", "run", str(case)],
                          capture_output=True, text=True, timeout=TIMEOUT_S)
    rows = RbcCase(case).steps()
    return proc, rows


def _check(proc, rows, n_cells: int, end_s: float):
    report = proc.stdout[-2000:] + proc.stderr[-2000:]
    assert rows, report
    # completes, or stops saying why (foamrbc's errors start "foamrbc: error:")
    if proc.returncode != 0:
        assert "foamrbc: error:" in proc.stderr and "Everything computed so far is kept" in proc.stderr, report
    else:
        assert float(rows[-1]["time_s"]) == pytest.approx(end_s, rel=1e-9), report
    for row in rows:
        assert all(math.isfinite(float(v)) for v in row.values()), row
    for k in range(n_cells):
        v0 = float(rows[0][f"volume_m3_{k}"])
        assert abs(float(rows[-1][f"volume_m3_{k}"]) / v0 - 1) < 1e-6, k
        # what the point motion lost and the dilation gave back: no step may lose a large piece (a
        # broken step), nor the run a steady leak. Measured (largest step / total): constriction
        # 3.3e-3 / 1.25 % (L/D 0.33 -> 0.91 in 15 ms), 4x flow 1.7e-3 / 1.44 % in 5 ms, five cells
        # 4.2e-4 / 0.30 %, 3 um bottleneck 6.4e-4 / 0.40 %; the 60 ms parachute 4.2e-4 / 0.4 %
        corrections = [abs(float(r[f"volume_correction_{k}"])) for r in rows]
        assert max(corrections) < 5e-3, (k, max(corrections))
        assert sum(corrections) < 0.02, (k, sum(corrections))
    return proc.returncode


def test_a_5_um_constriction(tmp_path):
    # a 8.5 um capillary narrowed to 5.0 um diameter over a 10 um transition that starts 2 um in
    # front of the cell's rim: the cell is squeezed within the run
    end = 0.015
    scene = _scene("capillary-1",
                   capillary={"profile": "bottleneck", "radius_um": 4.25, "throat_radius_um": 2.5,
                              "throat_start_um": 10.0, "throat_length_um": 100.0, "transition_um": 10.0,
                              "start_um": -40.0, "end_um": 200.0},
                   cells={"mean_position_um": 0.0, "count": 1},
                   mesh={"size_um": 0.7},
                   time={"end_s": end, "max_dt_s": 1e-3, "write_interval_s": end / 3})
    proc, rows = _run(tmp_path, scene)
    _check(proc, rows, 1, end)
    # the cell was pushed into the narrowing: faster than it started
    assert float(rows[-1]["velocity_x_m_s_0"]) > 1.2 * float(rows[0]["velocity_x_m_s_0"])


def test_five_cells_5_um_apart(tmp_path):
    end = 0.005
    scene = _scene("capillary-5",
                   capillary={"profile": "constant", "radius_um": 4.25, "start_um": -80.0, "end_um": 200.0},
                   cells={"count": 5, "spacing_um": 5.0, "mean_position_um": 0.0},
                   mesh={"size_um": 0.7},
                   time={"end_s": end, "max_dt_s": 1e-3, "write_interval_s": end})
    proc, rows = _run(tmp_path, scene)
    _check(proc, rows, 5, end)
    # the cells keep their order (none passed through another)
    xs = [float(rows[-1][f"centroid_x_m_{k}"]) for k in range(5)]
    assert xs == sorted(xs) or xs == sorted(xs, reverse=True)


def test_four_times_the_seed_flow_rate(tmp_path):
    end = 0.005
    scene = _scene("capillary-1",
                   capillary={"profile": "constant", "radius_um": 4.25, "start_um": -40.0, "end_um": 200.0},
                   cells={"count": 1, "mean_position_um": 0.0},
                   flow={"mean_velocity_m_s": 4 * 5.0e-4},
                   mesh={"size_um": 0.7},
                   time={"end_s": end, "max_dt_s": 5e-4, "write_interval_s": end})
    proc, rows = _run(tmp_path, scene)
    _check(proc, rows, 1, end)
    # carried at about the faster flow: more than twice the seed's mean plasma velocity
    assert float(rows[-1]["velocity_x_m_s_0"]) > 2 * 5.0e-4


def test_the_seeds_3_um_bottleneck(tmp_path):
    # bottleneck-camera's geometry (4.5 um radius, 3 um throat, 3.6 um cell) with the throat's
    # transition starting 2 um in front of the cell's rim
    end = 0.015
    scene = _scene("bottleneck-camera",
                   capillary={"throat_start_um": 10.0, "throat_length_um": 100.0, "transition_um": 10.0,
                              "start_um": -40.0, "end_um": 200.0},
                   cells={"mean_position_um": 0.0},
                   mesh={"size_um": 0.7},
                   time={"end_s": end, "max_dt_s": 1e-3, "write_interval_s": end / 3})
    proc, rows = _run(tmp_path, scene)
    _check(proc, rows, 1, end)
    assert float(rows[-1]["velocity_x_m_s_0"]) > 1.1 * float(rows[0]["velocity_x_m_s_0"])


def test_a_train_whose_cell_nearly_fills_the_period(tmp_path):
    # An Evans-Fung train in a 12 um tube with the membrane's area term (pries-trains-area): a
    # 7.1 um period for a cell 7.8 um across, its rear ~2 um from the inlet. The fluid next to the
    # ends drifted 0.44 um behind the frame in 5 ms; with the ends held at the frame's x the
    # column next to the inlet was squashed to nothing at ~5.3 ms (45 -> 76 deg in two steps, then
    # a floating-point exception in the mesh motion or the next linear solve). The ends now move
    # with the fluid next to them.
    end = 0.0075
    scene = _scene("train",
                   physics={"freeze_steady_flow": True},
                   capillary={"radius_um": 6.0},
                   cells={"shape": "evans-fung", "tube_hematocrit": 0.1177},
                   membrane={"area_modulus_Pa": 1695.0},
                   flow={"mean_velocity_m_s": 1.0e-3, "reference_diameter_um": 12.0},
                   time={"end_s": end, "dt_s": 5.0e-5, "max_dt_s": 5.0e-4, "write_interval_s": end})
    proc, rows = _run(tmp_path, scene)
    assert _check(proc, rows, 1, end) == 0
    # the ends kept the mesh next to them: no fold, no remesh
    assert max(float(r["max_non_orthogonality_deg"]) for r in rows) < 60
