"""make-case of a tweezers scene: the 3D cell as an OpenFOAM polyMesh that checkMesh passes."""

import pytest
import yaml

from foamrbc.case import make_case
from foamrbc.scene import load_scene

pytestmark = [pytest.mark.solver, pytest.mark.openfoam]


def test_tweezers_case_has_the_3d_cell_with_its_zones_and_patches(tmp_path):
    scene_file = tmp_path / "tiny.yaml"
    scene_file.write_text(yaml.safe_dump({
        "scene": "tiny-tweezers", "physics": {"flow": False, "species": False}, "cells": {"shape": "seed"},
        "tweezers": {"forces_pN": [0, 5], "element_size_um": 0.8, "contact_diameter_um": 2.5,
                     "fit_modulus_uN_m": None}}))
    case = tmp_path / "case"
    summary = make_case(load_scene(scene_file), case, progress=lambda *_: None)
    mesh = summary["mesh"]
    assert mesh["checkMesh"] == "Mesh OK"
    assert mesh["cells"]["hexahedra"] == mesh["membrane_hexahedra"]  # the membrane, 3 layers
    assert mesh["cells"]["tetrahedra"] > 0 and mesh["cells"]["pyramids"] > 0  # the cytosol
    poly = case / "constant" / "polyMesh"
    zones = (poly / "cellZones").read_text()
    assert "membrane_0" in zones and "cytosol_0" in zones
    boundary = (poly / "boundary").read_text()
    for patch in ("outer", "bead_pulled", "bead_held"):
        assert patch in boundary
