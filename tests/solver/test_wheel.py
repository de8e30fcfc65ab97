"""The wheel alone makes a working foamrbc: built from the working tree, installed in a fresh
virtual environment (dependencies borrowed from the test environment's site-packages, the
checkout itself out of reach), it lists the built-in scenes, makes the smoke case and runs it."""

from __future__ import annotations

import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]

pytestmark = [pytest.mark.openfoam, pytest.mark.build,
              pytest.mark.skipif(shutil.which("git") is None or not (REPO / ".git").exists(),
                                 reason="needs the git checkout to know the project's files")]


def _source_copy(dst: Path) -> Path:
    """The project's files as they are in the working tree (no build/ or egg-info in the checkout)."""
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=REPO, check=True,
                           capture_output=True, text=True).stdout.split()
    for rel in files:
        src = REPO / rel
        if src.is_file():
            (dst / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / rel)
    return dst


def test_the_wheel_lists_makes_and_runs_the_smoke_scene(tmp_path):
    source = _source_copy(tmp_path / "source")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", str(source),
                    "-w", str(tmp_path / "dist")], check=True, cwd=tmp_path)
    wheel = next((tmp_path / "dist").glob("foamrbc-*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    scenes = sorted(p.stem for p in (REPO / "cases").glob("*.yaml"))
    shipped = [Path(n) for n in names if n.startswith("foamrbc/scenes/") and n.endswith(".yaml")]
    assert sorted(p.stem for p in shipped if p.parent.name == "scenes") == scenes
    sweeps = sorted(p.stem for p in (REPO / "cases" / "sweeps").glob("*.yaml"))
    assert sorted(p.stem for p in shipped if p.parent.name == "sweeps") == sweeps
    for template in (REPO / "templates").rglob("*"):
        rel = template.relative_to(REPO / "templates")
        if template.is_file() and rel.parts[0] in ("0", "constant", "system"):
            assert f"foamrbc/templates/{rel.as_posix()}" in names
    packages = {p.parent.relative_to(REPO).as_posix() for p in (REPO / "foamrbc").rglob("__init__.py")}
    assert packages <= {str(Path(n).parent) for n in names}
    assert "foamrbc/openfoam/src/foamrbc/Make/files" in names or any(n.endswith("/Make/files") for n in names)

    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    subprocess.run([sys.executable, "-m", "pip", "--python", str(venv / "bin" / "python"), "install", "-q",
                    "--no-deps", str(wheel)], check=True)
    site = Path(subprocess.run([str(venv / "bin" / "python"), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               check=True, capture_output=True, text=True).stdout.strip())
    # the dependencies, not foamrbc: the test environment's foamrbc is an editable install whose
    # finder a path line does not load
    (site / "borrowed-dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")

    work = tmp_path / "elsewhere"
    work.mkdir()

    def foamrbc(*args: str) -> str:
        done = subprocess.run([str(venv / "bin" / "foamrbc"), *args], cwd=work, capture_output=True, text=True)
        assert done.returncode == 0, done.stdout + done.stderr
        return done.stdout

    where = subprocess.run([str(venv / "bin" / "python"), "-c", "import foamrbc; print(foamrbc.__file__)"],
                           cwd=work, check=True, capture_output=True, text=True).stdout
    assert Path(where.strip()).is_relative_to(venv)
    listed = [line.split()[0] for line in foamrbc("scenes").splitlines() if line.strip()]
    assert listed == scenes
    foamrbc("make-case", "smoke", "-o", "smoke")
    foamrbc("run", "smoke")
    assert (work / "smoke" / "results.h5").is_file()
    assert (work / "smoke" / ".foamrbc" / "finished").is_file()
