"""A run killed with kill -9 and resumed ends with the same series as an uninterrupted run."""

from __future__ import annotations

import csv
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest

from foamrbc.case import make_case
from foamrbc.cli import main
from foamrbc.foam import build
from foamrbc.run import set_aside_incomplete_times
from foamrbc.scene import load_scene, resolve

pytestmark = [pytest.mark.openfoam, pytest.mark.build,
              pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")]

STEPS = 6


def _smoke_case(path):
    raw = load_scene("smoke")
    base_dir = raw.pop("_base_dir", None)
    raw["time"].update({"end_s": STEPS * 1e-4, "dt_s": 1e-4, "max_dt_s": 1e-4, "adaptive": False,
                        "write_interval_s": 1e-4})
    make_case(resolve(raw, base_dir=base_dir), path, progress=lambda *_: None)
    return path


def _rows(case):
    with open(case / "postProcessing" / "rbcFoam" / "steps.csv") as f:
        return list(csv.DictReader(f))


def test_killed_run_resumes_to_the_same_series(tmp_path):
    build(progress=lambda *_: None)
    whole = _smoke_case(tmp_path / "whole")
    assert main(["run", str(whole)]) == 0
    # the final state is written even where the end time is not a whole number of write
    # intervals in floating point (6e-4 / 1e-4 = 5.999...)
    written = [float(p.name) for p in whole.iterdir() if p.is_dir() and p.name[0].isdigit()]
    assert max(written) == pytest.approx(STEPS * 1e-4)

    cut = _smoke_case(tmp_path / "cut")
    proc = subprocess.Popen([sys.executable, "-m", "foamrbc.cli", "run", str(cut)], start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    steps_csv = cut / "postProcessing" / "rbcFoam" / "steps.csv"
    deadline = time.time() + 300
    while time.time() < deadline:
        if steps_csv.exists() and len(steps_csv.read_text().splitlines()) >= 4:  # header + 3 steps
            break
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)  # the run loop and rbcFoam, mid-step
    proc.wait()
    done_before = len(_rows(cut))
    assert 3 <= done_before < STEPS

    assert main(["run", str(cut)]) == 0
    a, b = _rows(whole), _rows(cut)
    assert [float(r["time_s"]) for r in b] == pytest.approx([float(r["time_s"]) for r in a], rel=1e-9)
    # Same series. Measured differences after the restart (smoke, 6 steps, cut after 3): position and
    # L/D 5e-6 and 2e-6, cell velocity 2e-5, outlet pressure 1.7e-4 relative (before the mesh
    # motion was solved to convergence: L/D 3.6e-5). Tightening the outer tolerances 100 times
    # does not shrink them, so they are not the iteration tolerance: some solver state is not
    # reproduced on restart (noted in docs/rbcFoam.md). The bounds are those measurements x ~3.
    bounds = {"centroid_x_m_0": 2e-5, "aspect_ratio_0": 1e-5, "velocity_x_m_s_0": 1e-4, "p_outlet_Pa": 5e-4}
    for key, bound in bounds.items():
        assert [float(r[key]) for r in b] == pytest.approx([float(r[key]) for r in a], rel=bound), key

def test_a_time_cut_short_is_set_aside_not_restarted_from(tmp_path):
    case = _smoke_case(tmp_path / "case")
    assert main(["run", str(case)]) == 0
    last = max((p for p in case.iterdir() if p.is_dir() and p.name[0].isdigit() and p.name != "0"),
               key=lambda p: float(p.name))
    u = last / "U"
    u.write_text(u.read_text()[: len(u.read_text()) // 2])  # what a kill during the write leaves
    assert set_aside_incomplete_times(case) == [last.name]
    assert (case / "history" / f"incomplete-{last.name}" / "U").exists() and not last.exists()
