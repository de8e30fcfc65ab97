"""L/D of runs against a reference run at the same positions of the cell.

The reference is a run of the same scene remeshed often enough that its mesh stays fresh (e.g.
``quality: {max_non_orthogonality_deg: 50}``): where two mesh motions disagree it tells which is
the closer. Each run's L/D (cell 0) is interpolated at the positions asked and compared with the
reference's at the same positions, as a relative difference; a position past either run's end is
left blank.

    .venv/bin/python benchmarks/ld_against_reference.py REFERENCE RUN [RUN ...] --at 100 495 500 510

Positions are the cell's centroid in micrometres (the capillary's coordinate).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from foamrbc.case.rbc_case import RbcCase

UM = 1e-6


def aspect_ratio_along(case: Path) -> tuple[np.ndarray, np.ndarray]:
    """(centroid x [m], L/D) of cell 0 at each step."""
    rows = RbcCase(case).steps()
    if not rows:
        raise SystemExit(f"{case}: no step in steps.csv yet")
    x = np.array([float(r["centroid_x_m_0"]) for r in rows])
    ld = np.array([float(r["aspect_ratio_0"]) for r in rows])
    return x, ld


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("reference", type=Path)
    parser.add_argument("runs", type=Path, nargs="+")
    parser.add_argument("--at", type=float, nargs="+", required=True, help="cell positions [um]")
    args = parser.parse_args()
    x_ref, ld_ref = aspect_ratio_along(args.reference)
    print(f"reference {args.reference}: cell {x_ref[0] / UM:.1f} -> {x_ref[-1] / UM:.1f} um")
    print(f"{'position um':>28} " + " ".join(f"{a:>8g}" for a in args.at))
    print(f"{'reference L/D':>28} " + " ".join(
        f"{np.interp(a * UM, x_ref, ld_ref):8.4f}" if a * UM <= x_ref[-1] else f"{'':8}" for a in args.at))
    for run in args.runs:
        x, ld = aspect_ratio_along(run)
        cells = []
        for a in args.at:
            if x[0] <= a * UM <= min(x[-1], x_ref[-1]):
                cells.append(f"{100 * (np.interp(a * UM, x, ld) / np.interp(a * UM, x_ref, ld_ref) - 1):+7.2f}%")
            else:
                cells.append(f"{'':8}")
        print(f"{str(run)[-28:]:>28} " + " ".join(cells))


if __name__ == "__main__":
    main()
