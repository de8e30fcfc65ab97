"""The OpenFOAM source headers and wmake, from Debian's source package.

Debian's ``openfoam`` package ships programs and libraries but no headers and
no wmake. We fetch the *matching* source package through apt (adding a
``deb-src`` entry derived from the machine's own apt sources, so no mirror is
ever named here), unpack only ``wmake/``, ``src/`` and ``etc/``, build wmake's
two tools and the lnInclude folders of the libraries foamrbc compiles against.
The tree lives in foamrbc's cache and is reused by every build.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

from ..errors import BuildError
from .installation import _DEBIAN_WM, debian_source_dir

#: libraries whose headers foamrbc's C++ includes (lnInclude is made for each)
HEADER_LIBRARIES = (
    "OpenFOAM",
    "OSspecific/POSIX",
    "fileFormats",
    "surfMesh",
    "meshTools",
    "finiteVolume",
    "ODE",
    "dynamicMesh",
    "dynamicFvMesh",
    "fvMotionSolver",
)

READY_MARKER = ".foamrbc-ready"
APT_SOURCES_DIR = Path("/etc/apt/sources.list.d")
OUR_SOURCES = APT_SOURCES_DIR / "foamrbc-deb-src.sources"
OUR_LIST = APT_SOURCES_DIR / "foamrbc-deb-src.list"


def _is_root() -> bool:
    return os.geteuid() == 0


def _run(cmd: list[str], cwd: Path | None = None, env: dict | None = None, what: str = "") -> str:
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    if proc.returncode != 0:
        raise BuildError(f"{what or cmd[0]} failed ({' '.join(cmd)}):\n{proc.stdout[-2000:]}{proc.stderr[-2000:]}")
    return proc.stdout


def source_version() -> str:
    """The source version of the installed ``openfoam`` package (binNMU suffix dropped)."""
    out = _run(["dpkg-query", "-W", "-f", "${source:Version}", "openfoam"], what="dpkg-query")
    if not out.strip():
        raise BuildError("the Debian package 'openfoam' is not installed; run `bash setup.sh`")
    return out.strip()


def _src_stanzas_from_deb822(text: str) -> list[str]:
    """deb822 stanzas with ``Types: deb`` rewritten as ``deb-src`` (disabled ones skipped)."""
    out = []
    for stanza in re.split(r"\n\s*\n", text.strip()):
        fields = {}
        for line in stanza.splitlines():
            if line.startswith("#") or ":" not in line or line[0].isspace():
                continue
            key, value = line.split(":", 1)
            fields[key.strip().lower()] = value.strip()
        if "deb" not in fields.get("types", "").split() or fields.get("enabled", "yes").lower() == "no":
            continue
        lines = [ln for ln in stanza.splitlines() if not ln.startswith("#")]
        lines = ["Types: deb-src" if ln.lower().startswith("types:") else ln for ln in lines]
        out.append("\n".join(lines))
    return out


def derived_deb_src_entries() -> tuple[list[str], list[str]]:
    """deb-src entries mirroring the machine's apt sources: (deb822 stanzas, one-line entries)."""
    stanzas, lines = [], []
    for path in sorted(APT_SOURCES_DIR.glob("*.sources")):
        if path != OUR_SOURCES:
            stanzas += _src_stanzas_from_deb822(path.read_text())
    one_line_files = [Path("/etc/apt/sources.list")] + sorted(APT_SOURCES_DIR.glob("*.list"))
    for path in one_line_files:
        if path.is_file() and path != OUR_LIST:
            for line in path.read_text().splitlines():
                if re.match(r"^\s*deb\s", line):
                    lines.append(re.sub(r"^\s*deb\s", "deb-src ", line, count=1))
    return stanzas, lines


def _apt_has_source() -> bool:
    proc = subprocess.run(["apt-cache", "showsrc", "openfoam"], capture_output=True, text=True)
    return proc.returncode == 0 and "Package: openfoam" in proc.stdout


def ensure_deb_src() -> None:
    """Make apt able to fetch openfoam's source package (root only)."""
    if _apt_has_source():
        return
    if not _is_root():
        raise BuildError(
            "apt cannot fetch the openfoam source package and foamrbc is not root. Run once:\n"
            "    sudo .venv/bin/foamrbc build"
        )
    stanzas, lines = derived_deb_src_entries()
    if not stanzas and not lines:
        raise BuildError("no apt 'deb' sources found to derive a deb-src entry from (/etc/apt/sources.list*)")
    header = "# Added by foamrbc: source packages of the machine's own apt sources (for OpenFOAM headers)\n"
    if stanzas:
        OUR_SOURCES.write_text(header + "\n\n".join(stanzas) + "\n")
    if lines:
        OUR_LIST.write_text(header + "\n".join(lines) + "\n")
    _run(["apt-get", "update", "-qq"], what="apt-get update")
    if not _apt_has_source():
        raise BuildError("added deb-src entries but apt still cannot find the openfoam source package")


def _download(download_dir: Path, version: str) -> Path:
    """Fetch the source package; return the upstream (orig) tarball."""
    download_dir.mkdir(parents=True, exist_ok=True)
    origs = list(download_dir.glob("openfoam_*.orig.tar.*"))
    if not origs:
        ensure_deb_src()
        _run(["apt-get", "source", "--download-only", f"openfoam={version}"], cwd=download_dir,
             what="apt-get source")
        origs = list(download_dir.glob("openfoam_*.orig.tar.*"))
    if not origs:
        raise BuildError(f"apt-get source left no openfoam_*.orig.tar.* in {download_dir}")
    return origs[0]


def _unpack(orig: Path, dest: Path) -> None:
    """Unpack wmake/, src/ and etc/ only, dropping the tarball's top folder."""
    first = subprocess.run(f"tar -tf '{orig}' | head -n 1", shell=True, capture_output=True, text=True)
    top = first.stdout.strip().split("/", 1)[0]
    if not top:
        raise BuildError(f"cannot list {orig}: {first.stderr}")
    tmp = dest.with_name(dest.name + ".partial")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    # GNU tar is several times faster than tarfile on this 45 MB bzip2 archive
    _run(["tar", "-xf", str(orig), "-C", str(tmp), "--strip-components=1", "--wildcards",
          f"{top}/wmake/*", f"{top}/src/*", f"{top}/etc/*"], what="tar")
    shutil.rmtree(dest, ignore_errors=True)
    tmp.rename(dest)


def _wmake_env(src: Path) -> dict[str, str]:
    env = dict(os.environ)
    env.update(_DEBIAN_WM)
    env.update(WM_PROJECT_DIR=str(src), WM_DIR=str(src / "wmake"), FOAM_SRC=str(src / "src"),
               PATH=f"{src / 'wmake'}{os.pathsep}{env.get('PATH', '')}")
    return env


def ensure_source(progress=print) -> Path:
    """The unpacked, wmake-ready source tree (fetched and prepared on first use)."""
    src = debian_source_dir()
    if (src / READY_MARKER).is_file():
        return src
    version = source_version()
    progress(f"fetching the OpenFOAM {version} source package (headers and wmake) ...")
    orig = _download(src.parent / "download", version)
    progress(f"unpacking wmake/, src/, etc/ from {orig.name} ...")
    _unpack(orig, src)
    env = _wmake_env(src)
    progress("building wmake's tools and the lnInclude folders ...")
    _run(["./Allmake"], cwd=src / "wmake" / "src", env=env, what="wmake/src/Allmake")
    for lib in HEADER_LIBRARIES:
        _run(["wmakeLnInclude", "-u", str(src / "src" / lib)], env=env, what=f"wmakeLnInclude {lib}")
    (src / READY_MARKER).write_text(version + "\n")
    return src
