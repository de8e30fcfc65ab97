"""Compiling foamrbc's C++ (``foamrbc/openfoam``) with wmake, cached by a source hash.

Every directory under ``foamrbc/openfoam`` with a ``Make/files`` is a wmake
target: libraries (``LIB =``) are built first, then programs (``EXE =``). The
sources are copied into ``<cache>/build/<hash>/src`` and built there, so the
checkout stays clean and each source state has its own binaries: switching
branches back and forth never rebuilds, and a second set-up does nothing slow.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

from ..errors import BuildError
from .installation import OpenFOAMInstallation, find_installation
from .paths import CXX_SOURCE_DIR, cache_dir

BUILD_RECORD = "build.json"


def _source_files(root: Path = CXX_SOURCE_DIR) -> list[Path]:
    skip = {"lnInclude", "linux64GccDPInt32Opt"}
    return sorted(
        p for p in root.rglob("*")
        if p.is_file() and not (set(p.relative_to(root).parts) & skip) and "Make/linux64" not in str(p)
    )


def source_hash(installation: OpenFOAMInstallation | None = None) -> str:
    """Hash of every C++ source file and of the OpenFOAM it is compiled against."""
    inst = installation or find_installation()
    h = hashlib.sha256()
    h.update(f"{inst.kind}|{inst.version}|{inst.package_version}|{inst.wm_options}".encode())
    for path in _source_files():
        h.update(str(path.relative_to(CXX_SOURCE_DIR)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


@dataclass(frozen=True)
class BuildDir:
    root: Path

    @property
    def bin(self) -> Path:
        return self.root / "bin"

    @property
    def lib(self) -> Path:
        return self.root / "lib"

    @property
    def record(self) -> Path:
        return self.root / BUILD_RECORD


def build_dir(hash_: str) -> BuildDir:
    return BuildDir(cache_dir() / "build" / hash_)


def _targets(src_root: Path) -> list[Path]:
    """wmake target directories, libraries first."""
    dirs = [p.parent.parent for p in src_root.rglob("Make/files")]

    def is_library(d: Path) -> bool:
        lines = (d / "Make" / "files").read_text().splitlines()
        return any(line.replace(" ", "").startswith("LIB=") for line in lines)

    return sorted(dirs, key=lambda d: (not is_library(d), str(d)))


def build_status(installation: OpenFOAMInstallation | None = None) -> dict:
    """What `foamrbc doctor` reports: hash, whether it is built, where, and which programs."""
    inst = installation or find_installation()
    h = source_hash(inst)
    bd = build_dir(h)
    status = {"hash": h, "built": bd.record.is_file(), "dir": str(bd.root)}
    if status["built"]:
        status.update(json.loads(bd.record.read_text()))
    return status


def build(force: bool = False, progress=print, installation: OpenFOAMInstallation | None = None) -> BuildDir:
    """Build (if needed) and return the build directory of the current sources."""
    inst = installation or find_installation()
    if inst.kind == "debian" and inst.source_dir is None:
        from .source import ensure_source

        ensure_source(progress)
        inst = find_installation()
    h = source_hash(inst)
    bd = build_dir(h)
    if bd.record.is_file() and not force:
        return bd

    shutil.rmtree(bd.root, ignore_errors=True)
    src_copy = bd.root / "src"
    shutil.copytree(CXX_SOURCE_DIR, src_copy, ignore=shutil.ignore_patterns("lnInclude", "linux64*"))
    bd.bin.mkdir(parents=True)
    bd.lib.mkdir(parents=True)
    env = inst.build_env(bd.bin, bd.lib)
    env.setdefault("WM_NCOMPPROCS", str(os.cpu_count() or 1))
    log_path = bd.root / "build.log"
    started = time.time()
    with open(log_path, "w") as log:
        for target in _targets(src_copy):
            name = target.relative_to(src_copy)
            progress(f"wmake {name}")
            proc = subprocess.run(["wmake"], cwd=target, env=env,
                                  stdout=log, stderr=subprocess.STDOUT)
            if proc.returncode != 0:
                tail = log_path.read_text()[-3000:]
                raise BuildError(f"wmake failed in {name} (full log: {log_path}):\n{tail}")
    record = {
        "hash": h,
        "openfoam": f"{inst.kind} {inst.version} {inst.package_version or ''}".strip(),
        "built_at": time.strftime("%Y-%m-%dT%H:%M:%S"),
        "build_seconds": round(time.time() - started, 1),
        "programs": sorted(p.name for p in bd.bin.iterdir()),
        "libraries": sorted(p.name for p in bd.lib.iterdir()),
    }
    bd.record.write_text(json.dumps(record, indent=2))
    return bd


def built_env() -> dict[str, str]:
    """Runtime environment with foamrbc's built programs and libraries first on the paths."""
    inst = find_installation()
    bd = build_dir(source_hash(inst))
    if not bd.record.is_file():
        raise BuildError("foamrbc's OpenFOAM code is not built for the current sources; run `foamrbc build`")
    return inst.runtime_env(bd.bin, bd.lib)
