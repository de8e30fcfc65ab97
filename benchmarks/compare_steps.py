"""Bit-for-bit guard of a refactor: two runs of the same cases give the same steps.csv.

Compares every column of each case's ``postProcessing/rbcFoam/steps.csv`` as text, except the
wall-time columns, and the remesh log but for its seconds; prints one line per case and exits 1
on any difference. The guard of a change that must not change behaviour:

    # before the change: make the cases, keep a pristine copy, run them
    for s in smoke parachute; do .venv/bin/foamrbc make-case $s -o before/$s; done
    .venv/bin/foamrbc make-case oxygen-short.yaml -o before/oxygen-short   # oxygen-6.5, time.end_s 0.006
    cp -a before pristine; for c in before/*; do .venv/bin/foamrbc run $c; done
    # after it: run the pristine copies, compare
    cp -a pristine after; for c in after/*; do .venv/bin/foamrbc run $c; done
    .venv/bin/python benchmarks/compare_steps.py before after smoke parachute oxygen-short
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

from foamrbc.case.rbc_case import REMESH_LOG, STEPS_CSV


def _rows(path: Path) -> list[list[str]]:
    with open(path, newline="") as f:
        return list(csv.reader(f))


def compare(before: Path, after: Path) -> tuple[bool, str]:
    a, b = _rows(before / STEPS_CSV), _rows(after / STEPS_CSV)
    if a[0] != b[0]:
        return False, "different columns"
    kept = [i for i, name in enumerate(a[0]) if "wall_time" not in name]
    excluded = sorted(name for name in a[0] if "wall_time" in name)
    first = next((k for k, (r, s) in enumerate(zip(a[1:], b[1:]), start=1)
                  if [r[i] for i in kept] != [s[i] for i in kept]), None)
    same = first is None and len(a) == len(b)
    text = (f"{len(a) - 1} vs {len(b) - 1} steps, {len(kept)} columns (not {', '.join(excluded)}): "
            + ("identical" if same else f"DIFFERENT from step {first or min(len(a), len(b))}"))
    log_a, log_b = before / REMESH_LOG, after / REMESH_LOG
    if log_a.is_file() or log_b.is_file():
        def strip(rows):  # the seconds a remesh took are timing
            return [r[:3] + r[4:] for r in rows]
        remeshes_same = log_a.is_file() and log_b.is_file() and strip(_rows(log_a)) == strip(_rows(log_b))
        same = same and remeshes_same
        text += f"; {len(_rows(log_a)) - 1 if log_a.is_file() else 0} remeshes " + \
            ("identical" if remeshes_same else "DIFFERENT")
    return same, text


def main() -> int:
    ap = argparse.ArgumentParser(description="compare the steps.csv of the same cases run twice")
    ap.add_argument("before", type=Path, help="folder of the cases run before the change")
    ap.add_argument("after", type=Path, help="folder of the same cases run after it")
    ap.add_argument("cases", nargs="+", help="case names inside both folders")
    args = ap.parse_args()
    ok = True
    for name in args.cases:
        same, text = compare(args.before / name, args.after / name)
        ok &= same
        print(f"{name}: {text}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
