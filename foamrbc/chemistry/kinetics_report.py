"""The kinetics scene's report: PNG figures and a small index.html.

Figures are drawn on Agg canvases directly (matplotlib.figure.Figure), so
no global pyplot backend is switched for the rest of the program.
"""

from __future__ import annotations

import html
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

import foamrbc

from .mechanism import Mechanism

#: Red-cell transit time of a pulmonary capillary at rest, s ([L], docs/reference/parameters.md).
CAPILLARY_TRANSIT_S = 0.75


def _save(fig: Figure, path: Path) -> str:
    FigureCanvasAgg(fig)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    return path.name


def _equilibrium_figure(path: Path, summary: dict, equilibrium: dict) -> str:
    fig = Figure(figsize=(6, 4.2))
    ax = fig.add_subplot()
    ax.plot(equilibrium["po2_mmHg"], equilibrium["so2"], lw=2)
    p50 = summary["p50_mmHg"]
    ax.axvline(p50, color="0.5", ls="--", lw=1)
    ax.axhline(0.5, color="0.5", ls="--", lw=1)
    ax.plot([p50], [0.5], "o", color="C3")
    ax.annotate(f"P50 = {p50:.2f} mmHg\nHill n = {summary['hill_n_at_p50']:.2f}", (p50, 0.5),
                xytext=(p50 + 12, 0.35), arrowprops={"arrowstyle": "->"})
    ax.set_xlabel("PO$_2$ (mmHg)")
    ax.set_ylabel("SO$_2$")
    ax.set_xlim(equilibrium["po2_mmHg"][0], equilibrium["po2_mmHg"][-1])
    ax.set_ylim(0, 1)
    ax.set_title("MWC equilibrium saturation")
    ax.grid(alpha=0.3)
    return _save(fig, path)


def _transient_figure(path: Path, transients: dict, suffix: str, title: str) -> str:
    closed = suffix == "closed"
    fig = Figure(figsize=(6.5, 7.0 if closed else 4.2))
    axes = fig.subplots(2 if closed else 1, 1, squeeze=False)[:, 0]
    for k, (label, (tr, _)) in enumerate((l, v) for l, v in transients.items() if l.endswith("_" + suffix)):
        traj = tr.trajectory
        t = traj.t_s[traj.t_s > 0]
        color = f"C{k}"
        name = f"{tr.step.name} {tr.step.po2_before_mmHg:g} → {tr.step.po2_after_mmHg:g} mmHg"
        # in a closed volume SO2 moves by < 1 %: show the change, not the level
        offset = tr.so2_initial if closed else 0.0
        axes[0].semilogx(t, traj.so2[traj.t_s > 0] - offset, color=color, lw=2, label=name)
        for t_mark, frac, marker in ((tr.half_time_s, 0.5, "o"), (tr.t90_s, 0.9, "s")):
            if np.isfinite(t_mark):
                axes[0].plot([t_mark], [tr.so2_initial - offset + frac * (tr.so2_final - tr.so2_initial)], marker,
                             color=color, ms=6)
        if closed:
            axes[1].semilogx(t, tr.po2_mmHg[traj.t_s > 0], color=color, lw=2, label=name)
    axes[0].set_ylabel("SO$_2$ − SO$_2$(0)" if closed else "SO$_2$")
    axes[0].set_title(title + " (○ half-time, □ 90 % time)")
    axes[0].legend(fontsize=8)
    if closed:
        axes[1].set_ylabel("free PO$_2$ (mmHg)")
    axes[-1].set_xlabel("time after the step (s)")
    for ax in axes:
        ax.grid(alpha=0.3, which="both")
    return _save(fig, path)


def _phi_figure(path: Path, rows: list[dict]) -> str:
    fig = Figure(figsize=(6, 4.2))
    ax = fig.add_subplot()
    phi = [r["phi"] for r in rows]
    keys = [k for k in rows[0] if k != "phi"]
    for k, key in enumerate(keys):
        ax.semilogy(phi, [r[key] for r in rows], "o-" if key.endswith("half_time_s") else "s--",
                    color=f"C{k // 2}", label=key.replace("_s", "").replace("_", " "))
    ax.axhline(CAPILLARY_TRANSIT_S, color="k", lw=1, ls=":")
    ax.text(phi[0], CAPILLARY_TRANSIT_S * 1.15, "capillary transit 0.75 s", fontsize=8)
    ax.set_xlabel("switching split φ")
    ax.set_ylabel("time at fixed PO$_2$ (s)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    return _save(fig, path)


def _table(header: list[str], rows: list[list]) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in row) + "</tr>" for row in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def _ms(t: float) -> str:
    return f"{t * 1e3:.4g}"


def write_report(report_dir: Path, mech: Mechanism, settings: dict, summary: dict, equilibrium: dict,
                 transients: dict) -> Path:
    report_dir = Path(report_dir)
    report_dir.mkdir(parents=True, exist_ok=True)
    images = [
        _equilibrium_figure(report_dir / "equilibrium.png", summary, equilibrium),
        _transient_figure(report_dir / "transients_fixed.png", transients, "fixed", "PO$_2$ held fixed"),
        _transient_figure(report_dir / "transients_closed.png", transients, "closed", "closed volume, O$_2$ depleted"),
        _phi_figure(report_dir / "phi_table.png", summary["phi_table"]),
    ]
    solver = settings["solver"]
    calib = _table(["quantity", "value"], [
        ["on-rate factor F", f"{mech.on_rate_factor:.8f}"],
        ["P50 before calibration (mmHg)", f"{summary['p50_uncalibrated_mmHg']:.3f}"],
        ["P50 (mmHg)", f"{summary['p50_mmHg']:.3f} (target {mech.p50_target_mmHg:g})"],
        ["Hill n at P50", f"{summary['hill_n_at_p50']:.3f}"],
        ["K_R, K_T (µM)", f"{mech.K_R_molm3 * 1e3:.4f}, {mech.K_T_molm3 * 1e3:.2f}"],
        ["L0, c, φ", f"{mech.L0:.5g}, {mech.c:.6g}, {mech.phi:g}"],
        ["solver", f"{solver['engine']} {solver['method']}, rtol {solver['rtol']:g}, atol {solver['atol_molm3']:g} mol/m³"],
    ])
    trans = _table(
        ["transient", "PO2 before → after (mmHg)", "SO2 initial", "SO2 final", "final PO2 (mmHg)",
         "t50 (ms)", "t90 (ms)", "|ΔSO2| other engine"],
        [[label, f"{t['po2_before_mmHg']:g} → {t['po2_after_mmHg']:g}", f"{t['so2_initial']:.5f}",
          f"{t['so2_final']:.5f}", f"{t['po2_final_mmHg']:.3f}", _ms(t["half_time_s"]), _ms(t["t90_s"]),
          "—" if t["max_abs_so2_difference_cross_check"] is None else f"{t['max_abs_so2_difference_cross_check']:.1e}"]
         for label, t in summary["transients"].items()])
    rows = summary["phi_table"]
    keys = [k for k in rows[0] if k != "phi"]
    phi = _table(["φ"] + [k.replace("_s", " (ms)") for k in keys],
                 [[f"{r['phi']:g}"] + [_ms(r[k]) for k in keys] for r in rows])
    figures = "".join(f'<p><img src="{name}" alt="{name}"></p>' for name in images)
    page = f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>foamrbc kinetics</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}} table{{border-collapse:collapse;margin:1em 0}}
td,th{{border:1px solid #bbb;padding:.25em .6em;text-align:right}} img{{max-width:100%}}</style></head>
<body><h1>Hemoglobin kinetics</h1>
<p>Two-state MWC scheme, 10 species + O<sub>2</sub>, 26 one-way reactions, from
<code>{html.escape(str(mech.source_path))}</code>. foamrbc {foamrbc.__version__}. Data: <code>../results.h5</code>.</p>
<h2>Calibration and equilibrium</h2>{calib}
<h2>Transients</h2>
<p>Hemoglobin starts at equilibrium with the PO<sub>2</sub> before; at t = 0 the dissolved O<sub>2</sub> is set to the PO<sub>2</sub>
after and either held (fixed) or left to binding in a closed volume with {settings['closed_volume']['heme_molm3']:g} mM heme.
Times are to 50 % / 90 % of the SO<sub>2</sub> change to the analytic end state.</p>{trans}
<h2>Effect of the switching split φ (fixed PO<sub>2</sub>)</h2>{phi}
{figures}
</body></html>
"""
    index = report_dir / "index.html"
    index.write_text(page, encoding="utf-8")
    return index
