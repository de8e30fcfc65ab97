"""Every built-in scene makes a case whose mesh passes checkMesh, with the files the solver needs."""

from __future__ import annotations

import json
import shutil

import pytest

from foamrbc.case import make_case, needs_mesh
from foamrbc.cli import main
from foamrbc.foam import run_program
from foamrbc.scene import builtin_scenes, load_scene

pytestmark = pytest.mark.openfoam
needs_openfoam = pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")

MESHED = [name for name in builtin_scenes() if needs_mesh(load_scene(name))]


@needs_openfoam
@pytest.mark.parametrize("name", MESHED)
def test_builtin_scene_mesh_is_ok(tmp_path, name):
    case = tmp_path / name
    summary = make_case(load_scene(name), case, progress=lambda *_: None)
    run = run_program("checkMesh", case, ["-allGeometry", "-allTopology"], check=False)
    log = run.log.read_text()
    assert "Mesh OK." in log, log[-2000:]
    scene = load_scene(case / "scene.yaml")
    zones = summary["mesh"]["cells"]
    assert set(zones) == {"plasma"} | {f"{kind}_{k}" for k in range(scene["cells"]["count"])
                                       for kind in ("membrane", "cytosol")}
    for name_ in ("system/controlDict", "system/fvSchemes", "system/fvSolution", "0/U", "0/p",
                  "constant/transportProperties", "constant/membraneProperties", "scene.yaml"):
        assert (case / name_).is_file(), name_
    assert json.loads((case / "case-summary.json").read_text())["mesh"]["n_cells"] == sum(zones.values())


def test_kinetics_scene_needs_no_mesh(tmp_path):
    case = tmp_path / "k"
    summary = make_case(load_scene("kinetics"), case, progress=lambda *_: None)
    assert summary["mesh"] is None
    assert not (case / "constant").exists(), "a kinetics scene must not mesh anything"


def test_run_on_a_scene_without_its_solver_says_what_is_missing(tmp_path, capsys):
    case = tmp_path / "c1"
    assert main(["make-case", "capillary-1", "-o", str(case)]) == 0
    assert main(["make-case", "capillary-1", "-o", str(case)]) == 1, "an existing case is not overwritten"
    assert "--force" in capsys.readouterr().err
    # rbcFoam is not part of this version yet: the run must say so, not crash or hang
    assert main(["run", str(case)]) == 1
    err = capsys.readouterr().err
    assert "rbcFoam" in err and "mesh is ready" in err
