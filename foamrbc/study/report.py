"""``foamrbc report DIR`` on a study folder: the table rebuilt, its results drawn against the swept keys.

One figure per summary quantity that has a number for at least one case: the quantity against the
first swept key (x axis, logarithmic when its values span more than a decade), one line per
combination of the other swept keys. Only finished cases are drawn; failed ones are listed with
their reasons.
The page ``DIR/report/index.html`` shows the figures and the whole table.
"""

from __future__ import annotations

import datetime as _dt
import html
from pathlib import Path

import numpy as np

from .. import __version__
from .execute import read_study_record
from .table import write_table

#: quantities drawn, in this order, with their axis label; section columns (NAME@SECTION) follow
QUANTITIES = {
    "L_D": "L/D at the last step",
    "U_cell_over_U_mean": "U_cell / U_mean at the last step",
    "cell_length_m": "cell length L at the last step [m]",
    "U_cell_m_s": "cell velocity at the last step [m/s]",
    "excess_resistance_Pa_s_m3": "excess Δp/Q at the last step [Pa·s/m³]",
    "relative_excess_resistance": "excess Δp/Q / plasma-only Δp/Q, last step",
    "volume_drift_max": "largest |V/V0 − 1|",
    "remeshes": "remeshes",
    "solver_wall_time_s": "rbcFoam wall time [s]",
    "sweep_wall_time_s": "case wall time in the sweep [s]",
    "so2_095_distance_um": "SO₂ = 0.95 reached, µm into the permeable stretch",
    "so2_095_time_s": "time to SO₂ = 0.95 from the stretch's start [s]",
    "so2_leaving_stretch": "SO₂ leaving the permeable stretch",
}
SECTION_LABELS = {"L_D": "L/D", "U_cell_over_U_mean": "U_cell / U_mean",
                  "excess_resistance_Pa_s_m3": "excess Δp/Q [Pa·s/m³]", "cell_length_m": "cell length L [m]",
                  "U_cell_m_s": "cell velocity [m/s]"}


def _drawn_columns(frame) -> list[tuple[str, str]]:
    out = []
    for column, label in QUANTITIES.items():
        if column in frame and np.isfinite(frame[column].astype(float)).any():
            out.append((column, label))
    for column in frame.columns:
        if "@" in column and np.isfinite(frame[column].astype(float)).any():
            name, section = column.split("@", 1)
            out.append((column, f"{SECTION_LABELS.get(name, name)}, mean in {section.replace('_', ' ')}"))
    return out


def _slug(column: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in column)


def independent_keys(frame, keys: list[str]) -> list[str]:
    """The swept keys less those fixed by an earlier one (a zipped group's followers: ``time.dt_s`` zipped
    with ``flow.mean_velocity_m_s``), so a figure's curves and legend run over the study's axes."""
    kept: list[str] = []
    for key in keys:
        if not any(frame.groupby(j, dropna=False)[key].nunique(dropna=False).max() <= 1 for j in kept):
            kept.append(key)
    return kept


def figure(frame, axes: list[str], column: str, label: str, title: str):
    """``column`` against the first of the study's axes (:func:`independent_keys`), one curve per
    combination of the others."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x_key, *others = axes
    fig, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
    ok = frame[frame["state"] == "finished"]  # an interrupted case's numbers are not its result
    groups = ok.groupby(others, sort=False, dropna=False) if others else [((), ok)]
    for values, group in groups:
        values = values if isinstance(values, tuple) else (values,)
        group = group.sort_values(x_key)
        legend = ", ".join(f"{k.split('.')[1]} = {v:g}" if isinstance(v, float) else f"{k.split('.')[1]} = {v}"
                           for k, v in zip(others, values)) or None
        ax.plot(group[x_key], group[column].astype(float), "o-", label=legend)
    xs = frame[x_key]
    if np.issubdtype(xs.dtype, np.number) and xs.min() > 0 and xs.max() / xs.min() > 10:
        ax.set_xscale("log")
    ax.set_xlabel(x_key)
    ax.set_ylabel(label)
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    if others:
        ax.legend(fontsize=8)
    return fig


def write_study_report(study: Path, out_dir: Path | None = None) -> Path:
    """Rebuild the table, draw it against the swept keys, write ``report/index.html``; return its path."""
    import matplotlib.pyplot as plt

    from .table import read_table

    study = Path(study)
    record = read_study_record(study)
    table = write_table(study)
    frame = read_table(study)
    keys = record["keys"]
    out_dir = Path(out_dir) if out_dir else study / "report"
    (out_dir / "figures").mkdir(parents=True, exist_ok=True)
    images = []
    axes = independent_keys(frame, keys)
    for column, label in _drawn_columns(frame):
        fig = figure(frame, axes, column, label, f"{record['study']}: {column}")
        png = out_dir / "figures" / f"{_slug(column)}.png"
        fig.savefig(png, dpi=110)
        plt.close(fig)
        images.append((png, label))
    failed = frame[frame["state"] == "failed"]
    unfinished = frame[~frame["state"].isin(["finished", "failed"])]
    parts = [f"<h1>Study {html.escape(record['study'])}</h1>",
             f"<p>{html.escape(record.get('description') or '')}</p>",
             f"<p>Base scene <code>{html.escape(str(record['base']))}</code>; swept: "
             f"{', '.join(f'<code>{html.escape(k)}</code>' for k in keys)}; {len(frame)} cases, "
             f"{int((frame['state'] == 'finished').sum())} finished, {len(failed)} failed, "
             f"{len(unfinished)} not finished. Table: <code>{html.escape(str(table))}</code> "
             f"(<code>pandas.read_parquet</code>).</p>"]
    if len(failed):
        parts.append("<h2>Failed cases</h2><ul>" + "".join(
            f"<li><code>{html.escape(r.case)}</code>: {html.escape(str(r.reason))}</li>" for r in failed.itertuples())
            + "</ul>")
    parts.append("<h2>Results against the swept keys</h2>")
    for png, label in images:
        rel = png.relative_to(out_dir)
        parts.append(f'<figure><img src="{rel}" alt="{html.escape(label)}"><figcaption>{html.escape(label)}'
                     f"</figcaption></figure>")
    shown = [c for c in frame.columns if c in ("case", *keys, "state", "reason") or c in QUANTITIES or "@" in c]
    parts.append("<h2>Table</h2>" + frame[shown].to_html(index=False, na_rep="", float_format=lambda v: f"{v:.5g}"))
    stamp = _dt.datetime.now().isoformat(timespec="seconds")
    page = (f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(record['study'])}</title>"
            "<style>body{font-family:sans-serif;max-width:1100px;margin:auto} img{max-width:100%} "
            "table{border-collapse:collapse;font-size:12px} td,th{border:1px solid #ccc;padding:2px 4px}</style>"
            f"</head><body>{''.join(parts)}<p><small>foamrbc {__version__}, {stamp}</small></p></body></html>")
    index = out_dir / "index.html"
    index.write_text(page)
    return index
