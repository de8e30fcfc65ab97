"""Oxygen uptake along a capillary: the numbers the oxygen issue asks of `oxygen-6.5` / `oxygen-7.5`.

Runs (or resumes) the case with `foamrbc run` unless ``--summary-only``, then prints from its record:
the middle cell's volume-mean SO2 where it leaves the permeable stretch (or where it is now), the
distance from the stretch's start to SO2 = 0.95, where in the middle cell saturation is lowest at
the last written time (axial offset from the cell's centroid and radius, in µm), and the largest
per-step O2 balance residual.

    .venv/bin/python benchmarks/oxygen_transit.py CASE [--scene oxygen-6.5] [--summary-only]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from foamrbc.case import make_case
from foamrbc.cli import main as cli
from foamrbc.post import load
from foamrbc.case.rbc_case import RbcCase
from foamrbc.post.case_mesh import mesh_at
from foamrbc.post.oxygen import (case_mechanism, front_face_centres, hemoglobin_saturation, middle_cell,
                                 read_species_fields)
from foamrbc.post.summary import crossing
from foamrbc.scene import load_scene

UM = 1e-6


def lowest_saturation(case: Path, results, k: int, near_x: float | None = None) -> str:
    """Where cell k's SO2 is lowest at the last time with species fields written, or at the written
    time when its centroid was nearest ``near_x`` [m]."""
    mech = case_mechanism(results)
    candidates = list(reversed(RbcCase(case).all_times()))
    if near_x is not None:
        t, x = results.steps["time_s"], results.cells["centroid_x_m"][:, k]
        candidates.sort(key=lambda item: abs(np.interp(item[0], t, x) - near_x))
    for time_s, owner, time_dir in candidates:
        mesh = mesh_at(owner, time_dir)
        try:
            fields = read_species_fields(time_dir, mech, mesh.n_cells)
        except FileNotFoundError:
            continue
        cytosol = mesh.cell_zones[f"cytosol_{k}"]
        so2 = hemoglobin_saturation(fields, mech)[cytosol]
        owners, centres = front_face_centres(mesh)
        xr = np.full((mesh.n_cells, 2), np.nan)
        xr[owners] = centres
        xr = xr[cytosol]
        i = int(np.nanargmin(so2))
        # along the axis: where the cytosol begins (the rear) and ends (the front) near r = 0
        near_axis = xr[:, 1] <= 2 * np.nanmin(xr[:, 1]) + 0.1 * UM
        rear, front = np.nanmin(xr[near_axis, 0]), np.nanmax(xr[near_axis, 0])
        return (f"t = {time_s:.4g} s: lowest SO2 {so2[i]:.4f} (cell mean {np.nanmean(so2):.4f}, highest "
                f"{np.nanmax(so2):.4f}) at r = {xr[i, 1] / UM:.2f} um of {np.nanmax(xr[:, 1]) / UM:.2f}, "
                f"{(xr[i, 0] - rear) / UM:.2f} um from the cytosol's rear on the axis "
                f"(its axial extent there {(front - rear) / UM:.2f} um)")
    return "no written time with species fields"


def summary(case: Path, near_x: float | None = None) -> None:
    results = load(case)
    scene = results.scene
    k = middle_cell(results)
    x = results.cells["centroid_x_m"][:, k]
    so2 = results.cells["so2"][:, k]
    start, end = scene["oxygen"]["permeable_start_um"] * UM, scene["oxygen"]["permeable_end_um"] * UM
    print(f"{case}: {results.n_steps} steps, middle cell {k} at {x[-1] / UM:.1f} um, SO2 {so2[-1]:.4f}")
    if x[-1] >= end:
        print(f"  SO2 leaving the permeable stretch (x = {end / UM:.0f} um): {np.interp(end, x, so2):.4f}")
    else:
        print(f"  not yet at the end of the permeable stretch ({end / UM:.0f} um)")
    at = crossing(x, so2, 0.95)
    print("  SO2 = 0.95 " + (f"at x = {at / UM:.1f} um, {(at - start) / UM:.1f} um into the permeable stretch"
                             if at is not None else "not reached"))
    balance = results.steps.get("o2_balance_step")
    if balance is not None and len(balance):
        print(f"  O2 balance residual per step (of the O2 content): largest {np.nanmax(np.abs(balance)):.1e}")
    print("  " + lowest_saturation(case, results, k, near_x))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case", type=Path)
    ap.add_argument("--scene", default=None, help="scene to make the case from if it does not exist "
                                                  "(default: the case directory's name)")
    ap.add_argument("--summary-only", action="store_true", help="only read the record; do not run")
    ap.add_argument("--lowest-at", type=float, default=None, metavar="X_UM",
                    help="where saturation is lowest at the written time when the middle cell was nearest "
                         "X_UM (default: the last written time; at saturation the field is uniform)")
    args = ap.parse_args()
    if not args.summary_only:
        if not args.case.exists():
            make_case(load_scene(args.scene or args.case.name), args.case)
        status = cli(["run", str(args.case)])
        if status != 0:
            print(f"foamrbc run ended with status {status}; the summary is of what was computed")
    summary(args.case, None if args.lowest_at is None else args.lowest_at * UM)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
