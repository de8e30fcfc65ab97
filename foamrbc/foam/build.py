"""Compiling foamrbc's C++ (``foamrbc/openfoam``) with wmake, cached by a source hash.

The wmake targets under ``foamrbc/openfoam`` are built in the order ``TARGETS``
lists: the libraries under ``src/`` (each before the ones that link it), then the
programs under ``applications/``. The sources are copied into
``<cache>/build/<hash>/src`` and built there, so the checkout stays clean and
each source state has its own binaries: switching branches back and forth never
rebuilds, and a second set-up does nothing slow.
"""

from __future__ import annotations

import fcntl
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


#: wmake targets under ``foamrbc/openfoam``, in build order: each library before what links it
#: (libfoamrbc links libfoamrbcHemoglobinKinetics; the programs link both)
TARGETS = (
    "src/hemoglobinKinetics",
    "src/foamrbc",
    "applications/solvers/rbcFoam",
    "applications/utilities/foamrbcMeshQuality",
    "applications/utilities/foamrbcHbKinetics",
)


def _targets(src_root: Path) -> list[Path]:
    """The wmake target directories, in the order of TARGETS.

    A directory with a ``Make/files`` that TARGETS does not list is an error, not silently skipped
    or built in some order of its own.
    """
    found = {str(p.parent.parent.relative_to(src_root)) for p in src_root.rglob("Make/files")
             if "lnInclude" not in p.parts}
    unlisted = sorted(found - set(TARGETS))
    missing = [t for t in TARGETS if t not in found]
    if unlisted or missing:
        raise BuildError(
            "foamrbc/foam/build.py TARGETS does not match the wmake directories under "
            f"{src_root}: unlisted {unlisted}, missing {missing}"
        )
    return [src_root / t for t in TARGETS]


LATEST = "latest"


def _seed_from_previous_build(src_copy: Path) -> None:
    """Start from the last build's tree, objects included: wmake then recompiles only what changed."""
    latest = cache_dir() / "build" / LATEST
    if latest.is_symlink() and (latest.resolve() / "src").is_dir():
        shutil.copytree(latest.resolve() / "src", src_copy, symlinks=True, copy_function=shutil.copy2)


def _sync_sources(source: Path, target: Path) -> None:
    """Make target's sources equal source's; unchanged files keep their old mtime (and objects)."""
    wanted = {p.relative_to(source) for p in _source_files(source)}
    for rel in wanted:
        dst = target / rel
        if not dst.is_file() or dst.read_bytes() != (source / rel).read_bytes():
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(source / rel, dst)
    for path in _source_files(target):
        if path.relative_to(target) not in wanted:
            path.unlink()


def _drop_stale_dependencies(tree: Path) -> None:
    """A seed from another branch's build has lnInclude folders that miss this branch's new headers
    and hold links to headers it does not have, and wmake dependency files naming them ("No rule to
    make target ...lnInclude/X.H"): drop the lnInclude folders and every .dep file (wmake
    regenerates both; objects are kept)."""
    for folder in sorted(tree.rglob("lnInclude"), reverse=True):
        if folder.is_dir() and not folder.is_symlink():
            shutil.rmtree(folder)
    for dep in tree.rglob("*.dep"):
        dep.unlink()


def _wmake_all(inst: OpenFOAMInstallation, bd: BuildDir, progress, seeded: bool) -> None:
    shutil.rmtree(bd.root, ignore_errors=True)
    src_copy = bd.root / "src"
    if seeded:
        _seed_from_previous_build(src_copy)
    _sync_sources(CXX_SOURCE_DIR, src_copy)
    if seeded:
        _drop_stale_dependencies(src_copy)
    bd.bin.mkdir(parents=True)
    bd.lib.mkdir(parents=True)
    env = inst.build_env(bd.bin, bd.lib)
    env.setdefault("WM_NCOMPPROCS", str(os.cpu_count() or 1))
    log_path = bd.root / "build.log"
    with open(log_path, "w") as log:
        for target in _targets(src_copy):
            name = target.relative_to(src_copy)
            progress(f"wmake {name}")
            proc = subprocess.run(["wmake"], cwd=target, env=env,
                                  stdout=log, stderr=subprocess.STDOUT)
            if proc.returncode != 0:
                tail = log_path.read_text()[-3000:]
                raise BuildError(f"wmake failed in {name} (full log: {log_path}):\n{tail}")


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
    """Build (if needed) and return the build directory of the current sources.

    Builds are serialised by a lock in the cache: two processes asking at once
    (parallel test workers, two terminals) get one build, not a clobbered one.
    """
    lock_path = cache_dir() / "build" / ".lock"
    lock_path.parent.mkdir(parents=True, exist_ok=True)
    with open(lock_path, "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        return _build_locked(force, progress, installation)


def _build_locked(force: bool, progress, installation: OpenFOAMInstallation | None) -> BuildDir:
    inst = installation or find_installation()
    if inst.kind == "debian" and inst.source_dir is None:
        from .source import ensure_source

        ensure_source(progress)
        inst = find_installation()
    h = source_hash(inst)
    bd = build_dir(h)
    if bd.record.is_file() and not force:
        return bd

    started = time.time()
    try:
        _wmake_all(inst, bd, progress, seeded=True)
    except BuildError:
        # whatever the seeded tree still gets wrong (it has another branch's objects), a build
        # from scratch is only slower
        progress("incremental build failed; building from scratch")
        _wmake_all(inst, bd, progress, seeded=False)
    record = {
        "hash": h,
        "openfoam": f"{inst.kind} {inst.version} {inst.package_version or ''}".strip(),
        "built_at": time.strftime("%Y-%m-%dT%H:%M:%S"),
        "build_seconds": round(time.time() - started, 1),
        "programs": sorted(p.name for p in bd.bin.iterdir()),
        "libraries": sorted(p.name for p in bd.lib.iterdir()),
    }
    bd.record.write_text(json.dumps(record, indent=2))
    latest = cache_dir() / "build" / LATEST
    latest.unlink(missing_ok=True)
    latest.symlink_to(bd.root.name)
    return bd


def built_env() -> dict[str, str]:
    """Runtime environment with foamrbc's built programs and libraries first on the paths."""
    inst = find_installation()
    bd = build_dir(source_hash(inst))
    if not bd.record.is_file():
        raise BuildError("foamrbc's OpenFOAM code is not built for the current sources; run `foamrbc build`")
    return inst.runtime_env(bd.bin, bd.lib)
