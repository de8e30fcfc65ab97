"""Does a periodic train's steady state depend on where its cells started? (docs/validation/verification.md)

    .venv/bin/python benchmarks/train_uneven_start.py runs/train-uneven-start [--end 0.3]

The smoke train of tests/solver/test_periodic_train.py (a 2 um seed cell in a 3 um tube, mesh
0.6 um) with two cells per 16 um period, started evenly (8 and 8 um apart, centroid to centroid),
11 and 5 um apart and 13 and 3 um apart (``cells.offsets_um``). Each case is made and run in
DIR/NAME (a finished case is read, an interrupted one resumed). Prints, per case: the gap between
the two cells at the start, at the end of the start-up (0.03 s) and at the end, the two cells'
speed ratio and L/D at the end, eta_app/mu at 0.03 s and at the end, the outer area's change, the
remeshes and rbcFoam's wall time.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from foamrbc.case import make_case
from foamrbc.cli import main as cli
from foamrbc.post import load
from foamrbc.post.summary import case_summary
from foamrbc.post.train import train_series
from foamrbc.scene import resolve

UM = 1e-6
#: (name, cells.offsets_um): the centroids' gaps are 8 -/+ (b - a)
STARTS = (("even", None), ("11-5", [-1.5, 1.5]), ("13-3", [-2.5, 2.5]))


def scene(offsets: list[float] | None, end_s: float) -> dict:
    return resolve({
        "scene": "train-uneven-start",
        "physics": {"frame": "periodic"},
        "capillary": {"profile": "constant", "radius_um": 3.0},
        "cells": {"count": 2, "radius_um": 2.0, "spacing_um": 8.0, "mean_position_um": 0.0,
                  "offsets_um": offsets},
        "mesh": {"size_um": 0.6},
        "time": {"end_s": end_s, "dt_s": 1e-4, "max_dt_s": 1e-3, "write_interval_s": end_s / 3},
    })


def run(case: Path, offsets: list[float] | None, end_s: float):
    if not case.is_dir():
        make_case(scene(offsets, end_s), case, progress=print)
    if cli(["run", str(case)]) != 0:  # a finished case is only read
        raise SystemExit(f"{case}: rbcFoam did not finish (see {case}/log.rbcFoam)")
    return load(case)


def row(name: str, results) -> str:
    t = np.asarray(results.time_s)
    x = np.asarray(results.cells["centroid_x_m"])
    u = np.asarray(results.cells["velocity_x_m_s"])
    ld = np.asarray(results.cells["aspect_ratio"])
    area = np.asarray(results.cells["area_m2"])
    eta = np.asarray(train_series(results)["apparent_viscosity_ratio"])
    gap = (x[:, 1] - x[:, 0]) / UM
    early = int(np.searchsorted(t, 0.03))
    summary = case_summary(results)
    return (f"| {name} | {gap[0]:.2f} | {gap[early]:.2f} | {gap[-1]:.2f} | {u[-1, 1] / u[-1, 0] - 1:+.2%} "
            f"| {ld[-1, 0]:.4f}, {ld[-1, 1]:.4f} | {eta[early]:.4f} | {eta[-1]:.4f} "
            f"| {np.max(np.abs(area / area[0] - 1)):.1%} | {summary['remeshes']} | {summary['solver_wall_time_s']:.0f} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("output", type=Path, help="folder for the three cases")
    parser.add_argument("--end", type=float, default=0.3, help="end time [s] (default 0.3: ~440 um of travel)")
    args = parser.parse_args()
    args.output.mkdir(parents=True, exist_ok=True)
    rows = [row(name, run(args.output / name, offsets, args.end)) for name, offsets in STARTS]
    print(f"| start (gaps, um) | gap at the start | at 0.03 s | at {args.end:g} s | U_cell 2/1 - 1 | L/D (cells 1, 2) "
          "| eta_app/mu at 0.03 s | at the end | outer area, largest change | remeshes | wall time [s] |")
    print("|" + "---|" * 11)
    print("\n".join(rows))


if __name__ == "__main__":
    main()
