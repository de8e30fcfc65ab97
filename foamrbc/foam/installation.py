"""Finding OpenFOAM and making the environment of its subprocesses.

Two kinds of installation are supported:

* ``debian``: Debian's ``openfoam`` package (v1912 on Debian 12). Programs are in
  ``/usr/bin``, libraries in ``/usr/lib``, the etc tree in ``/usr/share/openfoam``;
  there are no headers and no wmake, so the build uses the matching source
  package unpacked in foamrbc's cache (see :mod:`foamrbc.foam.source`).
* ``sourced``: a user's own OpenFOAM whose ``etc/bashrc`` was sourced in the
  calling shell (``FOAM_SRC`` set and ``wmake`` on ``PATH``); its environment is
  used as it is.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

from ..errors import FoamrbcError
from .paths import cache_dir

DEBIAN_ETC = Path("/usr/share/openfoam")
DEBIAN_BIN = Path("/usr/bin")
DEBIAN_LIB = Path("/usr/lib")

# What Debian's etc/bashrc sets; wmake needs the derived WM_* names too.
_DEBIAN_WM = {
    "WM_PROJECT": "OpenFOAM",
    "WM_PROJECT_VERSION": "v1912",
    "WM_COMPILER_TYPE": "system",
    "WM_COMPILER": "Gcc",
    "WM_PRECISION_OPTION": "DP",
    "WM_LABEL_SIZE": "32",
    "WM_LABEL_OPTION": "Int32",
    "WM_COMPILE_OPTION": "Opt",
    "WM_MPLIB": "SYSTEMOPENMPI",
    "WM_ARCH": "linux64",
    "WM_ARCH_OPTION": "64",
    "WM_OPTIONS": "linux64GccDPInt32Opt",
    "FOAM_MPI": "openmpi-system",
}

# mpirun refuses to run as root without these (DESIGN.md §3)
_MPI_AS_ROOT = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}


class OpenFOAMNotFound(FoamrbcError):
    """No usable OpenFOAM; the message says how to install one."""


@dataclass(frozen=True)
class OpenFOAMInstallation:
    kind: str  # "debian" or "sourced"
    version: str  # e.g. "v1912"
    package_version: str | None  # Debian package version, e.g. "1912.200626-1+b1"
    etc_dir: Path  # WM_PROJECT_DIR for running programs
    bin_dir: Path
    lib_dir: Path
    source_dir: Path | None  # tree with src/ and wmake/ for building

    @property
    def wm_options(self) -> str:
        if self.kind == "sourced":
            return os.environ.get("WM_OPTIONS", "unknown")
        return _DEBIAN_WM["WM_OPTIONS"]

    def runtime_env(self, user_bin: Path | None = None, user_lib: Path | None = None) -> dict[str, str]:
        """Environment for running OpenFOAM programs (stock and foamrbc's)."""
        env = dict(os.environ)
        if self.kind == "debian":
            env.update(_DEBIAN_WM)
            env["WM_PROJECT_DIR"] = str(self.etc_dir)
        env.update(_MPI_AS_ROOT)
        if user_bin:
            env["PATH"] = f"{user_bin}{os.pathsep}{env.get('PATH', '')}"
        if user_lib:
            env["LD_LIBRARY_PATH"] = f"{user_lib}{os.pathsep}{env.get('LD_LIBRARY_PATH', '')}".rstrip(os.pathsep)
        env.setdefault("LC_ALL", "C")
        return env

    def build_env(self, user_bin: Path, user_lib: Path) -> dict[str, str]:
        """Environment for wmake, writing foamrbc's programs and libraries to user_bin/user_lib."""
        env = dict(os.environ)
        if self.kind == "debian":
            if self.source_dir is None:
                raise OpenFOAMNotFound("the OpenFOAM source headers are not unpacked; run `foamrbc build`")
            src = self.source_dir
            env.update(_DEBIAN_WM)
            env.update(
                WM_PROJECT_DIR=str(src),
                WM_DIR=str(src / "wmake"),
                FOAM_SRC=str(src / "src"),
                FOAM_LIBBIN=str(self.lib_dir),
                FOAM_APPBIN=str(self.bin_dir),
                PATH=f"{src / 'wmake'}{os.pathsep}{env.get('PATH', '')}",
            )
        env.update(FOAM_USER_APPBIN=str(user_bin), FOAM_USER_LIBBIN=str(user_lib))
        # wmake resolves -L$(FOAM_USER_LIBBIN) for our own libraries at link time
        env["LD_LIBRARY_PATH"] = f"{user_lib}{os.pathsep}{env.get('LD_LIBRARY_PATH', '')}".rstrip(os.pathsep)
        return env


def debian_source_dir() -> Path:
    """Where the Debian source package's wmake/ and src/ are unpacked."""
    return cache_dir() / "openfoam-src" / "OpenFOAM-v1912"


def _debian_package_version() -> str | None:
    if not shutil.which("dpkg-query"):
        return None
    out = subprocess.run(
        ["dpkg-query", "-W", "-f", "${Status}|${Version}", "openfoam"],
        capture_output=True, text=True,
    )
    if out.returncode != 0 or "installed" not in out.stdout.split("|")[0]:
        return None
    return out.stdout.split("|")[1]


def find_installation() -> OpenFOAMInstallation:
    """The OpenFOAM to use: a sourced one if active, else Debian's package."""
    if os.environ.get("FOAM_SRC") and os.environ.get("WM_PROJECT_DIR") and shutil.which("wmake"):
        etc = Path(os.environ["WM_PROJECT_DIR"])
        return OpenFOAMInstallation(
            kind="sourced",
            version=os.environ.get("WM_PROJECT_VERSION", "unknown"),
            package_version=None,
            etc_dir=etc,
            bin_dir=Path(os.environ.get("FOAM_APPBIN", etc / "bin")),
            lib_dir=Path(os.environ.get("FOAM_LIBBIN", etc / "lib")),
            source_dir=etc,
        )
    if (DEBIAN_ETC / "etc" / "bashrc").is_file() and (DEBIAN_BIN / "simpleFoam").is_file():
        src = debian_source_dir()
        return OpenFOAMInstallation(
            kind="debian",
            version="v1912",
            package_version=_debian_package_version(),
            etc_dir=DEBIAN_ETC,
            bin_dir=DEBIAN_BIN,
            lib_dir=DEBIAN_LIB,
            # only a tree that ensure_source finished preparing counts
            source_dir=src if (src / ".foamrbc-ready").is_file() else None,
        )
    raise OpenFOAMNotFound(
        "OpenFOAM not found. On Debian 12 run `bash setup.sh` from the foamrbc checkout "
        "(or, as root, `apt-get install -y openfoam`); or source your own OpenFOAM's etc/bashrc first."
    )
