"""The membrane's area term against the seed's solid over a transit (docs/validation/area-keeping.md).

    foamrbc sweep benchmarks/sweeps/capillary-1-area-modulus.yaml -o runs/capillary-1-area-modulus
    .venv/bin/python benchmarks/area_keeping.py runs/capillary-1-area-modulus

Prints, per area modulus K of the study (K = 0 is the seed's solid), per section of the capillary:
L/D, U_cell/U_mean and the cells' excess resistance, each with its relative difference from K = 0,
and the largest outer-area change over the transit, the remeshes and the solver's wall time. Any case
not finished is listed, not used.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from foamrbc.study.table import study_frame

QUANTITIES = (("L_D", "L/D", "{:.4f}"), ("U_cell_over_U_mean", "U_cell/U_mean", "{:.4f}"),
              ("excess_resistance_Pa_s_m3", "excess Δp/Q [Pa·s/m³]", "{:.3g}"))
K_COLUMN = "membrane.area_modulus_Pa"


def sections(frame) -> list[str]:
    """The capillary's sections, in the table's order (straight, minimum_at_50um, ...)."""
    seen = []
    for column in frame.columns:
        if column.startswith("L_D@"):
            seen.append(column.split("@", 1)[1])
    return seen


def _relative(value: float, base: float) -> str:
    if not (math.isfinite(value) and math.isfinite(base)) or base == 0:
        return ""
    return f" ({100 * (value / base - 1):+.1f} %)"


def area_table(frame) -> str:
    done = frame[frame.state == "finished"].sort_values(K_COLUMN)
    base = done[done[K_COLUMN] == 0]
    base = base.iloc[0] if len(base) else None
    shear = done["membrane.shear_modulus_Pa"]
    lines = ["| K [Pa] (K/G0) | K_a [mN/m] | section | " + " | ".join(h for _, h, _ in QUANTITIES) + " |",
             "|---|---:|---|" + "---:|" * len(QUANTITIES)]
    for (_, row), g0 in zip(done.iterrows(), shear):
        k = row[K_COLUMN]
        ka = k * row["membrane.thickness_um"] * 1e-3
        for section in sections(done):
            cells = []
            for name, _, fmt in QUANTITIES:
                value = row[f"{name}@{section}"]
                cell = fmt.format(value)
                if base is not None and k != 0:
                    cell += _relative(value, base[f"{name}@{section}"])
                cells.append(cell)
            lines.append(f"| {k:g} ({k / g0:g}) | {ka:.3g} | {section} | " + " | ".join(cells) + " |")
    lines += ["", "| K [Pa] | outer area, largest change over the transit | remeshes | rbcFoam wall time [s] |",
              "|---|---:|---:|---:|"]
    for _, row in done.iterrows():
        lines.append(f"| {row[K_COLUMN]:g} | {100 * row.area_drift_max:.2f} % | {int(row.remeshes)} | "
                     f"{row.solver_wall_time_s:.0f} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("study", type=Path, help="the study directory (foamrbc sweep -o DIR)")
    args = parser.parse_args(argv)
    frame = study_frame(args.study)
    if K_COLUMN not in frame.columns:
        raise SystemExit(f"{args.study}: the study's cases have no {K_COLUMN} (made before the area term)")
    for _, row in frame[frame.state != "finished"].iterrows():
        print(f"not used: {row.case} ({row.state}{': ' + row.reason if row.reason else ''})")
    if not (frame.state == "finished").any():
        raise SystemExit(f"{args.study}: no finished case yet")
    print(area_table(frame))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
