"""The tweezers report: D_A and D_T against force beside the measurements, and 3D renders of the cell."""

from __future__ import annotations

import html
from pathlib import Path

import h5py
import numpy as np

from ..post.renders import _plotter
from .fit import ScaledCurves, mills2004, suresh2005


def _figure(results: h5py.File, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ramp = results["ramp"]
    force, axial, transverse = ramp["force_pN"][:], ramp["axial_um"][:], ramp["transverse_um"][:]
    mu0 = float(results.attrs["mu0_uN_m"])
    mills, suresh = mills2004(), suresh2005()
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    for d, bars, colour, label in ((mills.axial_um, mills.axial_bar_um, "tab:blue", "D_A"),
                                   (mills.transverse_um, mills.transverse_bar_um, "tab:red", "D_T")):
        err = np.abs(bars - d[:, None]).T
        ax.errorbar(mills.force_pN, d, yerr=err, fmt="o", color=colour, capsize=3, ms=5,
                    label=f"{label}, {mills.name}")
    ax.plot(suresh.force_pN, suresh.axial_um, "s", mfc="none", color="tab:blue", ms=5, label=f"D_A, {suresh.name}")
    ax.plot(suresh.force_pN, suresh.transverse_um, "s", mfc="none", color="tab:red", ms=5,
            label=f"D_T, {suresh.name}")
    shown = force <= 1.1 * mills.force_pN.max()
    if shown.sum() < 2:
        shown = np.ones_like(shown)
    ax.plot(force[shown], axial[shown], "-", color="tab:blue", lw=2, label=f"model, mu0 = {mu0:.3g} uN/m")
    ax.plot(force[shown], transverse[shown], "-", color="tab:red", lw=2)
    if "fit" in results:
        best = float(results["fit"].attrs["modulus_uN_m"])
        curves = ScaledCurves(force, axial, transverse, mu0)
        grid = np.linspace(0.0, min(curves.reach(best), 1.1 * mills.force_pN.max()), 200)
        da, dt = curves(grid, best)
        ax.plot(grid, da, "--", color="tab:blue", lw=1.5, label=f"model, fitted mu0 = {best:.3g} uN/m")
        ax.plot(grid, dt, "--", color="tab:red", lw=1.5)
    ax.set_xlabel("force F [pN]")
    ax.set_ylabel("diameter [um]")
    ax.set_title(f"optical tweezers: {results.attrs['cell']} cell, {results.attrs['law']} membrane")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7.5, loc="center right")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def _render(points_um: np.ndarray, quads: np.ndarray, out: Path, title: str) -> None:
    import pyvista as pv

    faces = np.column_stack([np.full(len(quads), 4), quads]).ravel()
    surface = pv.PolyData(points_um, faces)
    plotter = _plotter((900, 520))
    plotter.add_mesh(surface, color="#c8504a", smooth_shading=True, show_edges=True, edge_color="#7a2a26",
                     line_width=0.3)
    plotter.add_text(title, font_size=11, color="black")
    plotter.camera_position = [(4.0, -22.0, 14.0), (2.0, 0.0, 0.0), (0.0, 0.0, 1.0)]
    plotter.screenshot(str(out))
    plotter.close()


def write_tweezers_report(case: Path) -> Path:
    case = Path(case)
    report = case / "report"
    report.mkdir(exist_ok=True)
    with h5py.File(case / "results.h5", "r") as f:
        _figure(f, report / "diameters.png")
        forces = f["shapes/force_pN"][:]
        positions = f["shapes/positions_um"]
        quads = f["mesh/outer_quads"][:]
        n_outer = int(quads.max()) + 1
        renders = []
        for wanted in (0.0, 100.0, 200.0):
            i = int(np.argmin(np.abs(forces - wanted)))
            name = f"cell-{forces[i]:.0f}pN.png"
            if name not in [r[0] for r in renders]:
                _render(positions[i][:n_outer], quads, report / name, f"F = {forces[i]:.0f} pN")
                renders.append((name, forces[i]))
        rows = "".join(f"<tr><td>{F:.1f}</td><td>{a:.3f}</td><td>{t:.3f}</td><td>{p:.4f}</td><td>{v:.1e}</td></tr>"
                       for F, a, t, p, v, r in zip(f["ramp/force_pN"], f["ramp/axial_um"], f["ramp/transverse_um"],
                                                   f["ramp/pressure_Pa"], f["ramp/volume_error"], f["ramp/requested"])
                       if r)
        fit = ""
        if "fit" in f:
            a = f["fit"].attrs
            band = a["band_uN_m"]
            band_text = ("no modulus keeps every point inside the error bars" if np.isnan(band).any()
                         else f"{band[0]:.3g} to {band[1]:.3g} uN/m")
            fit = (f"<p>Fitted mu0 = {a['modulus_uN_m']:.4g} uN/m (C = G0/30 kept; chi2 per point "
                   f"{a['chi2_per_point']:.3g}); curves inside every error bar: {band_text}; the scene's "
                   f"mu0 = {a['scene_modulus_uN_m']:.4g} uN/m.</p>")
        attrs = dict(f.attrs)
    images = "".join(f'<figure><img src="{n}" width="600"><figcaption>F = {F:.0f} pN</figcaption></figure>'
                     for n, F in renders)
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>tweezers: {html.escape(str(attrs['scene']))}</title>
</head><body><h1>Optical tweezers: {html.escape(str(attrs['cell']))} cell</h1>
<p>{html.escape(str(attrs['mesh']))}; {html.escape(str(attrs['law']))} membrane, G0 = {attrs['G0_Pa']:.4g} Pa,
C = {attrs['C_Pa']:.4g} Pa, h0 = {attrs['membrane_thickness_um']:.3g} um (mu0 = {attrs['mu0_uN_m']:.4g} uN/m);
{attrs['wall_time_s']:.0f} s.</p>
<img src="diameters.png" width="750">{fit}
<table border="1" cellpadding="3"><tr><th>F [pN]</th><th>D_A [um]</th><th>D_T [um]</th><th>cytosol pressure [Pa]</th>
<th>volume drift</th></tr>{rows}</table>
<p>Measurements: {html.escape(str(attrs['measurements']))}</p>{images}</body></html>"""
    index = report / "index.html"
    index.write_text(page)
    return index
