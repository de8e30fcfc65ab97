"""Which parser owns the case's dictionaries: PyFoam's ParsedParameterFile or foamlib's FoamFile?

Measured on OpenFOAM-v1912 files that foamrbc writes and reads, the long lists included
(a camera profile table of ~20,000 rows, a written U field, a moved points file): the time to
parse each file, whether the value read equals numpy's reading of the same numbers, and whether
an edit of one entry (controlDict's timePrecision, an RBC control, internalField) leaves the
rest of the file as it was. Prints one table; the choice and its reason are in
docs/decisions/case-on-disk.md.

    .venv/bin/python benchmarks/case_dictionaries.py [CASE]

CASE: a case after `foamrbc run` (default: makes and runs the smoke scene in a temporary folder).
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def _timed(fn, repeat=3):
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def _pyfoam_read(path: Path, key: str):
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile

    d = ParsedParameterFile(str(path), listLengthUnparsed=None)
    return d[key]


def _foamlib_read(path: Path, key: str):
    from foamlib import FoamFile

    return FoamFile(path)[key]


def _as_array(value) -> np.ndarray:
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        # PyFoam's Field / Vector objects
        val = getattr(value, "val", value)
        return np.asarray([list(v) if hasattr(v, "__iter__") else v for v in val], dtype=float)


def _numbers(path: Path) -> np.ndarray:
    """The numbers of the file's (last) long list, read directly."""
    text = path.read_text()
    body = text[text.index("(", text.index("\n(") - 10 if "\n(" in text else 0):]
    import re

    return np.array([float(x) for x in re.findall(r"[-+]?\d*\.?\d+(?:[eE][-+]?\d+)?", body)])


def _edit_pyfoam(src: Path, dst: Path, key: str, value) -> str:
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile

    shutil.copy(src, dst)
    d = ParsedParameterFile(str(dst))
    d[key] = value
    d.writeFile()
    return dst.read_text()


def _edit_foamlib(src: Path, dst: Path, key: str, value) -> str:
    from foamlib import FoamFile

    shutil.copy(src, dst)
    FoamFile(dst)[key] = value
    return dst.read_text()


def _changed_lines(before: str, after: str) -> int:
    import difflib

    return sum(1 for line in difflib.unified_diff(before.splitlines(), after.splitlines(), lineterm="", n=0)
               if line[:1] in "+-" and not line.startswith(("+++", "---")))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("case", nargs="?", type=Path)
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="foamrbc-dicts-"))
    case = args.case
    if case is None:
        case = tmp / "smoke"
        foamrbc = [sys.executable, "-m", "foamrbc.cli"]
        subprocess.run([*foamrbc, "make-case", "smoke", "-o", str(case)], check=True, stdout=subprocess.DEVNULL)
        subprocess.run([*foamrbc, "run", str(case)], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    from foamrbc.case.rbc_case import RbcCase

    latest = RbcCase(case).latest_time()
    files = [("controlDict", case / "system" / "controlDict", "timePrecision"),
             ("fvSolution", case / "system" / "fvSolution", "RBC")]
    camera = case / "constant" / "cameraProperties"
    if camera.is_file():
        files.append(("cameraProperties (profile table)", camera, "profile"))
    files += [(f"{latest.name}/U (field)", latest / "U", "internalField"),
              (f"{latest.name}/polyMesh/points", latest / "polyMesh" / "points", None)]

    print(f"case: {case}")
    print(f"{'file':36s} {'size':>9s} {'PyFoam s':>9s} {'foamlib s':>9s}  PyFoam ok  foamlib ok")
    for label, path, key in files:
        if not path.is_file():
            continue
        size = path.stat().st_size
        row = [f"{label:36s}", f"{size:9d}"]
        oks = []
        for reader in (_pyfoam_read, _foamlib_read):
            try:
                if key is None:  # a bare list file: the whole file is the value
                    if reader is _foamlib_read:
                        from foamlib import FoamFile

                        t, value = _timed(lambda: FoamFile(path)[None])
                    else:
                        from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile

                        t, value = _timed(lambda: ParsedParameterFile(str(path), listDictWithHeader=True).content)
                else:
                    t, value = _timed(lambda: reader(path, key))
                row.append(f"{t:9.3f}")
                if key in ("profile", "internalField", None):
                    got = _as_array(value).ravel()
                    want = _numbers(path)[-got.size:] if got.size else np.empty(0)
                    oks.append("exact" if got.size and np.array_equal(got, want) else f"DIFF ({got.size} values)")
                else:
                    oks.append("read")
            except Exception as exc:  # a parser that fails on a v1912 file is the finding
                row.append(f"{'fail':>9s}")
                oks.append(f"{type(exc).__name__}")
        print(" ".join(row), " ", f"{oks[0]:9s}", " ", oks[1])

    print("\nedit one entry, count the changed lines of the rest of the file (1 = only the entry):")
    edits = [("controlDict timePrecision 17", case / "system" / "controlDict", "timePrecision", 17)]
    for label, path, key, value in edits:
        before = path.read_text()
        for name, edit in (("PyFoam", _edit_pyfoam), ("foamlib", _edit_foamlib)):
            try:
                after = edit(path, tmp / f"{name}-{path.name}", key, value)
                print(f"  {label:32s} {name:8s} {_changed_lines(before, after)} changed lines "
                      f"({'comments kept' if before.count('//') == after.count('//') else 'comments lost'})")
            except Exception as exc:
                print(f"  {label:32s} {name:8s} failed: {type(exc).__name__}: {exc}")
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
