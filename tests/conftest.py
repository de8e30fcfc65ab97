"""Fixtures shared by the results and report tests."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from foamrbc.case import make_case
from foamrbc.scene import load_scene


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
