"""`foamrbc doctor`: what foamrbc found, and what to do about what is missing."""

from __future__ import annotations

import importlib.metadata
import platform

PYTHON_DEPS = ("numpy", "scipy", "pyyaml", "gmsh", "meshio", "pyvista", "h5py", "cantera", "foamlib",
               "matplotlib", "tqdm", "pytest")


def doctor(print_=print) -> int:
    from . import __version__
    from .foam.build import build_status
    from .foam.installation import OpenFOAMNotFound, find_installation

    problems: list[str] = []
    print_(f"foamrbc {__version__}, Python {platform.python_version()}")
    try:
        inst = find_installation()
    except OpenFOAMNotFound as exc:
        print_(f"OpenFOAM:        MISSING\n  {exc}")
        return 1
    print_(f"OpenFOAM:        {inst.version} ({inst.kind}{', package ' + inst.package_version if inst.package_version else ''})")
    print_(f"  etc tree:      {inst.etc_dir}")
    print_(f"  programs:      {inst.bin_dir}")
    print_(f"  libraries:     {inst.lib_dir}")
    if inst.source_dir:
        print_(f"  headers:       {inst.source_dir}")
    else:
        print_("  headers:       MISSING (OpenFOAM source package not unpacked)")
        problems.append("OpenFOAM source headers not unpacked: run `foamrbc build` (as root the first time)")
    status = build_status(inst)
    if status["built"]:
        print_(f"foamrbc build:   current (hash {status['hash']}, {status['openfoam']}, built {status['built_at']})")
        print_(f"  programs:      {', '.join(status['programs'])}")
        if status.get("libraries"):
            print_(f"  libraries:     {', '.join(status['libraries'])}")
        print_(f"  in:            {status['dir']}")
    else:
        print_(f"foamrbc build:   NOT BUILT for the current sources (hash {status['hash']})")
        problems.append("run `foamrbc build`")
    print_("Python dependencies:")
    for dep in PYTHON_DEPS:
        try:
            version = importlib.metadata.version(dep)
        except importlib.metadata.PackageNotFoundError:
            version = "MISSING"
            problems.append(f"Python package {dep} missing: run `bash setup.sh` (or .venv/bin/pip install -e .)")
        print_(f"  {dep:12s} {version}")
    if problems:
        print_("To do:")
        for p in problems:
            print_(f"  - {p}")
        return 1
    print_("All good.")
    return 0
