"""The test suite in two tiers, and fixtures shared by the results and report tests.

* ``tests/unit``: pure Python (geometry, scenes, kinetics against SciPy and Cantera, remapping,
  the run loop's decisions); seconds, no OpenFOAM program runs. ``pytest tests/unit``.
* ``tests/solver``: everything that runs an OpenFOAM program (checkMesh, simpleFoam, rbcFoam,
  foamrbc's compiled utilities) or the wheel; minutes. ``pytest tests/solver``.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from foamrbc.case import make_case
from foamrbc.scene import load_scene


def pytest_collection_modifyitems(config, items):
    # the tier as a marker too: `pytest -m unit` / `-m solver` select across folders
    for item in items:
        tier = "unit" if "unit" in Path(str(item.fspath)).parts[-2:-1] else "solver"
        item.add_marker(getattr(pytest.mark, tier))


@pytest.fixture(scope="module")
def smoke_mesh_case(tmp_path_factory) -> Path:
    case = tmp_path_factory.mktemp("mesh") / "smoke"
    make_case(load_scene("smoke"), case, progress=lambda *a: None)
    return case


@pytest.fixture
def case(smoke_mesh_case, tmp_path) -> Path:
    """A fresh copy of the smoke case (scene, mesh, 0/) without results."""
    dst = tmp_path / "smoke"
    shutil.copytree(smoke_mesh_case, dst)
    return dst
