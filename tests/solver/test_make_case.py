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
    # the settled-shape remesh: the default margin in a flow-only scene, the scene's own where it
    # sets one (capillary-1's attached ring needs none), off with species
    assert "remeshSettledAbove  0.0;" in (case / "system" / "fvSolution").read_text()
    three = tmp_path / "c3"
    assert main(["make-case", "capillary-3", "-o", str(three)]) == 0
    assert "remeshSettledAbove  10.0;" in (three / "system" / "fvSolution").read_text()
    # an oxygen scene's case carries the species dictionaries rbcFoam reads
    oxygen = tmp_path / "o2"
    assert main(["make-case", "oxygen-6.5", "-o", str(oxygen)]) == 0
    assert "remeshSettledAbove  0;" in (oxygen / "system" / "fvSolution").read_text()
    props = (oxygen / "constant" / "speciesProperties").read_text()
    assert "chemistry       kinetic;" in props and (oxygen / "constant" / "hemoglobinKinetics").is_file()
    # species without red cells have no solver: the run must say so, not crash or hang
    scene = tmp_path / "plasma-o2.yaml"
    scene.write_text("scene: plasma-o2\nphysics: {species: true}\ncells: {count: 0}\n"
                     "capillary: {radius_um: 3.0, start_um: -10, end_um: 10}\nmesh: {size_um: 1.0}\n")
    plasma = tmp_path / "plasma-o2"
    assert main(["make-case", str(scene), "-o", str(plasma)]) == 0
    assert main(["run", str(plasma)]) == 1
    err = capsys.readouterr().err
    assert "physics.species" in err and "rbcFoam only" in err


def test_rendered_dictionaries_parse_and_carry_the_scene(tmp_path):
    """Every rendered dictionary is valid OpenFOAM syntax (foamlib's parser, the case owner's) with
    the scene's values."""
    from foamlib import FoamFile

    scene = load_scene("capillary-1")
    case = tmp_path / "c1"
    make_case(scene, case, progress=lambda *_: None)
    for rel in ("system/controlDict", "system/fvSchemes", "system/fvSolution",
                "constant/transportProperties", "constant/membraneProperties"):
        FoamFile(case / rel).as_dict()  # raises on a syntax error
    transport = FoamFile(case / "constant/transportProperties")
    assert transport["zones"]["plasma"]["mu"] == pytest.approx(scene["fluid"]["plasma_viscosity_Pa_s"])
    assert transport["zones"]["cytosol"]["mu"] == pytest.approx(scene["fluid"]["cytosol_viscosity_Pa_s"])
    assert transport["nu"] == pytest.approx(scene["fluid"]["plasma_viscosity_Pa_s"] / scene["fluid"]["density_kg_m3"])
    law = FoamFile(case / "constant/membraneProperties")["mechanicalLaw"]
    assert law["type"] == "yeoh"
    assert law["G0"] == pytest.approx(56.5) and law["C"] == pytest.approx(1.883)
    # the seed's solid has no area term
    assert law["areaModulus"] == 0


@needs_openfoam
def test_mesh_quality_per_zone_on_a_made_case(tmp_path):
    """foamrbcMeshQuality on a wedge mesh with zones: whole-mesh figures equal checkMesh's (1 %)."""
    from foamrbc.foam import build

    build(progress=lambda *_: None)
    case = tmp_path / "c1"
    make_case(load_scene("capillary-1"), case, progress=lambda *_: None)
    out = case / "quality.json"
    run_program("foamrbcMeshQuality", case, ["-output", str(out)])
    regions = json.loads(out.read_text())["regions"]
    log = run_program("checkMesh", case, ["-allGeometry", "-allTopology"], check=False).log.read_text()
    import re

    max_non_orth = float(re.search(r"Mesh non-orthogonality Max: ([0-9.eE+-]+)", log).group(1))
    max_skew = float(re.search(r"Max skewness = ([0-9.eE+-]+)", log).group(1).rstrip("."))
    assert regions["mesh"]["max_non_orthogonality_deg"] == pytest.approx(max_non_orth, rel=0.01)
    assert regions["mesh"]["max_skewness"] == pytest.approx(max_skew, rel=0.01)
    assert set(regions) == {"mesh", "plasma", "membrane_0", "cytosol_0"}
    assert sum(regions[z]["cells"] for z in ("plasma", "membrane_0", "cytosol_0")) == regions["mesh"]["cells"]
    for zone in ("plasma", "membrane_0", "cytosol_0"):
        assert regions[zone]["max_non_orthogonality_deg"] <= regions["mesh"]["max_non_orthogonality_deg"]


def test_a_scene_of_its_own_radius_table_makes_a_case_that_keeps_the_table(tmp_path):
    """make-case copies a user's profile CSV into the case: the case is read, run and resumed from its
    own directory (it re-reads scene.yaml there), so a table next to the scene file must travel with it."""
    import yaml

    from foamrbc.case.rbc_case import RbcCase
    from foamrbc.resources import scenes_dir
    from foamrbc.scene.layout import capillary_profile

    source = tmp_path / "scene"
    source.mkdir()
    (source / "narrowing.csv").write_text("x_um,radius_um\n-50,3.0\n10,3.0\n30,2.8\n50,2.8\n")
    raw = yaml.safe_load((scenes_dir() / "smoke.yaml").read_text())
    raw["capillary"].update({"profile": "table", "table": "narrowing.csv"})
    (source / "scene.yaml").write_text(yaml.safe_dump(raw))
    case = tmp_path / "elsewhere" / "case"
    assert main(["make-case", str(source / "scene.yaml"), "-o", str(case)]) == 0
    shutil.rmtree(source)  # the original table is gone: the case has its own
    assert (case / "narrowing.csv").is_file()
    scene = RbcCase(case).scene
    assert scene["capillary"]["table"] == "narrowing.csv"
    assert capillary_profile(scene).radius(40e-6) == pytest.approx(2.8e-6, rel=1e-12, abs=0)
