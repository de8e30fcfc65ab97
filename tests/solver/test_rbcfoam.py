"""rbcFoam end to end on the smoke scene, and its refusals of bad case files.

The verification cases against exact answers are in test_rbcfoam_verification.py.
"""

from __future__ import annotations

import re
import shutil

import pytest

from foamrbc.case import make_case
from foamrbc.cli import main
from foamrbc.errors import OpenFOAMError
from foamrbc.foam import build, run_program
from foamrbc.foam.build import built_env
from foamrbc.scene import load_scene
from foamrbc.case.rbc_case import RbcCase

pytestmark = [pytest.mark.openfoam, pytest.mark.build,
              pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")]


def test_smoke_scene_runs_and_writes_its_records(tmp_path, capsys):
    case = tmp_path / "smoke"
    assert main(["make-case", "smoke", "-o", str(case)]) == 0
    assert main(["run", str(case)]) == 0, capsys.readouterr().err
    # the one-line summary at the end: distance, steps, remeshes, wall time
    summary = [line for line in capsys.readouterr().out.splitlines() if "cells moved" in line]
    assert len(summary) == 1 and " 2 steps, 0 remeshes, wall time " in summary[0], summary
    rows = RbcCase(case).steps()
    scene = load_scene(case / "scene.yaml")
    expected_steps = round(scene["time"]["end_s"] / scene["time"]["dt_s"])
    assert len(rows) == expected_steps
    for row in rows:
        assert all(v not in ("nan", "inf", "-nan") for v in row.values())
        assert int(float(row["outer_iterations"])) >= 2
    # the cell is carried downstream by the flow, faster than nothing and slower than the axis velocity
    assert float(rows[-1]["centroid_x_m_0"]) > float(rows[0]["centroid_x_m_0"]) > 0
    # the point motion alone changes membrane cell volumes (the column says by how much), but each
    # step restores every membrane cell's initial volume before the cell-wide dilation: at the end
    # all ratios equal the last step's dilation s^3
    assert max(float(r["membrane_cell_volume_error"]) for r in rows) > 1e-6
    ratios = _membrane_cell_volume_ratios(case, rows[-1]["time_s"])
    assert ratios.max() - ratios.min() < 1e-8
    assert ratios.mean() == pytest.approx(1 + float(rows[-1]["volume_correction_0"]), abs=1e-9)
    from foamrbc.post import load

    results = load(case)
    assert results.n_steps == len(rows)
    # a finished case is not re-run
    assert main(["run", str(case)]) == 0
    assert "already finished" in capsys.readouterr().out


def _membrane_cell_volume_ratios(case, time_s: str):
    from foamrbc.mesh.measure import cell_volumes, read_points, read_polymesh

    mesh = read_polymesh(case / "constant" / "polyMesh")
    before = cell_volumes(mesh)
    time_dir = RbcCase(case).latest_time()
    assert float(time_dir.name) == pytest.approx(float(time_s))
    mesh.points = read_points(time_dir / "polyMesh" / "points")
    cells = mesh.cell_zones["membrane_0"]
    return cell_volumes(mesh)[cells] / before[cells]


@pytest.fixture(scope="module")
def smoke_case(tmp_path_factory):
    build(progress=lambda *_: None)
    case = tmp_path_factory.mktemp("bad") / "template"
    make_case(load_scene("smoke"), case, progress=lambda *_: None)
    return case


def _broken(smoke_case, tmp_path, file, pattern, replacement):
    case = tmp_path / "case"
    shutil.copytree(smoke_case, case)
    path = case / file
    text, n = re.subn(pattern, replacement, path.read_text(), flags=re.M)
    assert n == 1, f"{pattern!r} not found in {file}"
    path.write_text(text)
    return case


@pytest.mark.parametrize(
    "file, pattern, replacement, named",
    [
        ("constant/membraneProperties", r"^\s*G0\s+[^;]+;", "    G0 -56.5;", "'G0' = -56.5"),
        ("constant/membraneProperties", r"^\s*C\s+[^;]+;", "", "needs the entry 'C'"),
        ("constant/membraneProperties", r"^\s*type\s+yeoh;", "    type yoeh;", "yoeh"),
        ("constant/membraneProperties", r"^nCells\s+1;", "nCells 2;", "membrane_1"),
        ("constant/membraneProperties", r"^\s*areaModulus\s+[^;]+;", "    areaModulus -5;", "'areaModulus' = -5"),
        ("constant/transportProperties", r"cytosol\s*\{\s*mu [^;]+;", "cytosol  { mu -1;", "cytosol.mu"),
    ],
)
def test_bad_case_file_fails_naming_the_entry(smoke_case, tmp_path, file, pattern, replacement, named):
    case = _broken(smoke_case, tmp_path, file, pattern, replacement)
    with pytest.raises(OpenFOAMError) as info:
        run_program("rbcFoam", case, env=built_env())
    assert named in info.value.foam_message


def test_remeshing_that_does_not_restore_quality_stops_with_the_reason(tmp_path, capsys):
    # a quality limit that no mesh of this geometry meets (the fresh smoke mesh has ~45 deg of
    # non-orthogonality): every step asks for a remesh and every remesh is as bad as before; the run
    # must stop saying so instead of remeshing after every step for ever
    from foamrbc.scene import resolve

    raw = load_scene("smoke")
    base_dir = raw.pop("_base_dir", None)
    raw.setdefault("quality", {})["max_non_orthogonality_deg"] = 5.0
    raw["time"].update({"end_s": 1e-3, "write_interval_s": 1e-3})
    case = tmp_path / "strict"
    make_case(resolve(raw, base_dir=base_dir), case, progress=lambda *_: None)
    assert main(["run", str(case)]) != 0
    err = capsys.readouterr().err
    assert "after a single step 3 times in a row" in err and "Everything computed so far is kept" in err
    # three requests, each one step after the last: the first two were remeshed, the third stops
    remeshes = RbcCase(case).remeshes()
    assert len(remeshes) == 2
    # results.h5 records both, as remeshes.csv does
    from foamrbc.post import load

    assert load(case).remesh_events == [(r.time_s, r.reason) for r in remeshes]
