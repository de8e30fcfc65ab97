"""Work against precision on a constricted stretch of capillary-1, from one study.

The study (``benchmarks/sweeps/capillary-1-work-precision.yaml``: mesh levels 0.7, 0.5, 0.35 um and
step limits 2, 1, 0.5 ms) runs with ``foamrbc sweep`` on a LocalCluster; its table
(``study.parquet``) gives each case's rbcFoam wall time and, per section of R(x), L/D,
U_cell/U_mean and excess resistance. This prints, for every case, the wall time and the relative
error of each of them against the finest case (the smallest mesh size, then the smallest step),
and draws wall time against error (one panel per quantity, the sections as markers).

    .venv/bin/python benchmarks/capillary_work_precision.py runs/work-precision [--run]
                                                           [--figure docs/figures/work-precision.png]

``--run`` runs (or resumes) the study first; without it the table must be there. The wall times
of one study were measured with two cases at a time on the same machine: ratios between them
hold, their absolute values are those of a shared machine.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from foamrbc.cli import main as cli

SWEEP = Path(__file__).parent / "sweeps" / "capillary-1-work-precision.yaml"
QUANTITIES = {"L_D": "L/D", "U_cell_over_U_mean": "U_cell/U_mean", "excess_resistance_Pa_s_m3": "excess Δp/Q"}
SIZE, STEP = "mesh.size_um", "time.max_dt_s"


def section_columns(table: pd.DataFrame, prefix: str) -> list[str]:
    """The per-section columns of a quantity that every finished case reached."""
    columns = [c for c in table.columns if c.startswith(prefix + "@")]
    return [c for c in columns if table[c].notna().all()]


def errors(table: pd.DataFrame) -> tuple[pd.DataFrame, pd.Series]:
    done = table[table["state"] == "finished"].sort_values([SIZE, STEP]).reset_index(drop=True)
    if done.empty:
        raise SystemExit("no finished case in the study yet")
    reference = done.iloc[0]
    out = done[[SIZE, STEP, "solver_wall_time_s", "steps", "remeshes"]].copy()
    for prefix in QUANTITIES:
        for column in section_columns(done, prefix):
            out[column] = (done[column] - reference[column]).abs() / abs(reference[column])
    return out, reference


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study", type=Path, help="the study's folder (foamrbc sweep -o)")
    ap.add_argument("--run", action="store_true", help="run (or resume) the study first")
    ap.add_argument("--figure", type=Path, help="write the work-precision figure here (PNG)")
    args = ap.parse_args()
    if args.run:
        cli(["sweep", str(SWEEP), "-o", str(args.study)])
    table = pd.read_parquet(args.study / "study.parquet")
    err, reference = errors(table)
    shown = [c for c in err.columns if "@" in c]
    print(f"reference: {reference[SIZE]:g} um, {reference[STEP]:g} s ({reference['solver_wall_time_s']:.0f} s)")
    for column in shown:
        print(f"  {column:58} {reference[column]:.5g}")
    header = f"{'mesh um':>7} {'max dt s':>8} {'wall s':>7} {'x fine':>6} {'steps':>5} {'remesh':>6} " + " ".join(
        f"{c.split('@')[0][:6] + '@' + c.split('@')[1][:14]:>22}" for c in shown)
    print(header)
    for _, row in err.iterrows():
        ratio = row["solver_wall_time_s"] / reference["solver_wall_time_s"]
        print(f"{row[SIZE]:7g} {row[STEP]:8g} {row['solver_wall_time_s']:7.0f} {ratio:6.2f} {int(row['steps']):5d}"
              f" {int(row['remeshes']):6d} " + " ".join(f"{100 * row[c]:21.2f}%" for c in shown))
    if args.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        others = err.iloc[1:]
        fig, axes = plt.subplots(1, len(QUANTITIES), figsize=(4.2 * len(QUANTITIES), 3.6), sharey=True)
        for ax, (prefix, label) in zip(axes, QUANTITIES.items()):
            for column, marker in zip([c for c in shown if c.startswith(prefix + "@")], "osd^v"):
                for size, group in others.groupby(SIZE):
                    ax.loglog(100 * group[column].clip(lower=1e-4), group["solver_wall_time_s"], marker,
                              label=f"{column.split('@')[1]}, {size:g} um", alpha=0.8)
                    for _, row in group.iterrows():
                        ax.annotate(f"{1e3 * row[STEP]:g} ms", (100 * max(row[column], 1e-4), row["solver_wall_time_s"]),
                                    fontsize=6, xytext=(3, 2), textcoords="offset points")
            ax.set_xlabel(f"error in {label} [%] against {reference[SIZE]:g} um, {1e3 * reference[STEP]:g} ms")
            ax.grid(True, which="both", alpha=0.3)
        axes[0].set_ylabel("rbcFoam wall time [s]")
        axes[-1].legend(fontsize=6)
        fig.tight_layout()
        args.figure.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(args.figure, dpi=130)
        print(f"figure: {args.figure}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
