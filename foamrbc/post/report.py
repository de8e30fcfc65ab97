"""``foamrbc report CASE [CASE ...]``: figures, renders and one HTML page.

For each case, ``results.h5`` is first brought up to date with what the solver
wrote (:func:`~foamrbc.post.results.sync_from_steps_csv`), so a report also
works on a run made by calling rbcFoam by hand. All cases share the figures'
axes; renders are per case, at a few output times (by default the first
written after the start, the middle one and the last; or those nearest to the
cell positions asked for).

Layout of the output folder::

    index.html
    figures/<figure>.png
    renders/<case>/slice_pressure_<i>.png, slice_velocity_<i>.png, cells_3d_<i>.png
    figures/so2_vs_position.png, renders/<case>/slice_so2_<i>.png, slice_po2_<i>.png   (species runs)

A species run (rbcFoam wrote so2_k) adds an oxygen section: SO₂ of the middle red
cell against position for all cases, and SO₂ and PO₂ around that cell with the O₂
flux in the plasma (:mod:`foamrbc.post.oxygen`) at the last output time, or near
the positions asked for.
"""

from __future__ import annotations

import datetime as _dt
import html
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import __version__
from ..scene import layout
from ..errors import FoamrbcError
from ..chemistry.units import MMHG_PA
from ..foam.fields import read_internal_field
from ..mesh.measure import PolyMesh
from . import oxygen, plots, renders
from ..case.rbc_case import RbcCase
from .case_mesh import mesh_at
from .derived import derive, local_radius, window_bounds
from .membrane_profile import outer_membrane_profiles
from .reader import ProfileSet, Results, load
from .results import results_path, sync_from_steps_csv
from .schema import RESULTS_FILE

#: renders per case when no positions are asked for
DEFAULT_RENDER_TIMES = 3


@dataclass
class Render:
    path: Path
    caption: str


@dataclass
class CaseRenders:
    label: str
    images: list[Render] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def case_results(case: Path) -> Results:
    """The case's results, up to date with its steps.csv; a clear refusal when there are none."""
    if not case.is_dir():
        raise FoamrbcError(f"{case}: no such case directory")
    has_csv, has_h5 = RbcCase(case).steps_csv.is_file(), results_path(case).is_file()
    if not (has_csv or has_h5):
        raise FoamrbcError(f"{case}: no results to report (neither {RESULTS_FILE} nor "
                           f"postProcessing/rbcFoam/steps.csv); run it first with `foamrbc run {case}`")
    if has_csv:
        sync_from_steps_csv(case)
    results = load(case)
    if results.n_steps == 0:
        why = ""
        if results.run_status:
            why = f" (solver: {results.run_status['state']} at t = {results.run_status['time_s']:g} s: " \
                  f"{results.run_status['reason']})"
        raise FoamrbcError(f"{case}: no completed time step in {RESULTS_FILE}{why}; nothing to report")
    return results


def _labels(cases: list[Path]) -> list[str]:
    names = [c.resolve().name for c in cases]
    if len(set(names)) == len(names):
        return names
    return [str(c) for c in cases]


def _file_stem(label: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", label).strip("_") or "case"


def profile_position(profile: ProfileSet) -> float:
    """Mean axial position [m] of the cells of a profile set (middle of each contour's x extent)."""
    return float(np.mean([(c[:, 0].min() + c[:, 0].max()) / 2 for c in profile.cells]))


def chosen_profiles(results: Results, positions_m: list[float] | None) -> list[ProfileSet]:
    """The output times to render: nearest to the positions asked for, else first/middle/last."""
    profiles = [p for p in results.profiles if p.cells]
    if not profiles:
        return []
    if positions_m:
        chosen = {min(range(len(profiles)), key=lambda i: abs(profile_position(profiles[i]) - x)) for x in positions_m}
        return [profiles[i] for i in sorted(chosen)]
    # The initial fields are at rest: start from the first time written after them
    later = [p for p in profiles if p.time_s > 0] or profiles
    idx = np.unique(np.linspace(0, len(later) - 1, min(DEFAULT_RENDER_TIMES, len(later))).round().astype(int))
    return [later[i] for i in idx]


def view_range(results: Results, profile: ProfileSet) -> tuple[float, float]:
    """Axial range [m] a render shows: the cells and two cell diameters either side, within the window.

    A standard-ALE window is the whole capillary (hundreds of µm): rendered
    whole, the cells would be a few pixels wide.
    """
    from .derived import camera_motion

    m_c, _ = camera_motion(results)
    lo, hi = window_bounds(results, m_c)
    win = layout.window(results.scene)
    lo_t = float(np.interp(profile.time_s, results.time_s, lo)) if lo.size else win.x_min
    hi_t = float(np.interp(profile.time_s, results.time_s, hi)) if hi.size else win.x_max
    x_min = min(c[:, 0].min() for c in profile.cells)
    x_max = max(c[:, 0].max() for c in profile.cells)
    margin = 2 * 2 * max(c[:, 1].max() for c in profile.cells)
    return max(lo_t, x_min - margin), min(hi_t, x_max + margin)


def _wall(results: Results, x_range: tuple[float, float]) -> np.ndarray:
    """The capillary wall (x, R(x)) [m] over an axial range."""
    x = np.linspace(x_range[0], x_range[1], 200)
    return np.column_stack([x, local_radius(results.scene, x)])


def render_case(results: Results, label: str, out_dir: Path, positions_m: list[float] | None) -> CaseRenders:
    """Slices (pressure, velocity magnitude) and revolved cells at the chosen output times of one case."""
    out = CaseRenders(label)
    chosen = chosen_profiles(results, positions_m)
    if not chosen:
        out.notes.append("no membrane profiles stored: no renders")
        return out
    out_dir.mkdir(parents=True, exist_ok=True)
    constants: dict[Path, PolyMesh] = {}
    for i, profile in enumerate(chosen):
        where = f"t = {profile.time_s * 1e3:.4g} ms, cells at x = {profile_position(profile) * 1e6:.2f} µm"
        x_range = view_range(results, profile)
        wall = _wall(results, x_range)
        found = RbcCase(results.case).locate_time(profile.source) if profile.source else None
        owner, time_dir = found if found else (results.case, None)
        try:
            if time_dir is not None and (time_dir / "U").is_file() and (time_dir / "p").is_file():
                if owner not in constants:
                    constants[owner] = mesh_at(owner, None)
                mesh = mesh_at(owner, time_dir if profile.time_s > 0 else None, constants[owner])
                section = renders.meridian_slice(mesh, time_dir).within(*x_range)
                outlines = outer_membrane_profiles(mesh)
                for field_name, stem, cmap in (("pressure [Pa]", "slice_pressure", "viridis"),
                                               ("velocity magnitude [m/s]", "slice_velocity", "magma")):
                    png = out_dir / f"{stem}_{i}.png"
                    renders.render_meridian_slice(section, field_name, outlines, png, wall,
                                                  title=f"{label}: {field_name}, {where}", cmap=cmap)
                    out.images.append(Render(png, f"Meridian section coloured by {field_name} ({where}); "
                                                  "black: outer membrane; grey: capillary wall."))
            else:
                out.notes.append(f"{where}: time directory '{profile.source}' with U and p not found: no slices")
            png = out_dir / f"cells_3d_{i}.png"
            renders.render_cells(profile.cells, png, wall_xr=wall, title=f"{label}: {where}")
            out.images.append(Render(png, f"Cells revolved about the axis ({where}), in the back half of the "
                                          "capillary wall."))
        except Exception as exc:  # a render failing must not lose the figures; say why on the page
            out.notes.append(f"{where}: render failed: {type(exc).__name__}: {exc}")
            print(f"foamrbc report: {label}: render at {where} failed: {exc}", file=sys.stderr)
    return out


# -- oxygen ---------------------------------------------------------------------------

#: arrows of O₂ flux across the height of an oxygen render (one per plasma cell is unreadable)
ARROWS_ACROSS = 14


def oxygen_profiles(results: Results, positions_m: list[float] | None) -> list[ProfileSet]:
    """The output times of the oxygen renders: near the positions asked for, else the last one."""
    if positions_m:
        return chosen_profiles(results, positions_m)
    written = [p for p in results.profiles if p.cells and p.source]
    return written[-1:]


def cell_view_range(results: Results, profile: ProfileSet, k: int) -> tuple[float, float]:
    """Axial range [m] of an oxygen render: red cell k and one cell diameter either side, within the
    range of the flow renders (the window)."""
    contour = profile.cells[k]
    diameter = 2 * contour[:, 1].max()
    lo, hi = view_range(results, profile)
    return max(lo, contour[:, 0].min() - diameter), min(hi, contour[:, 0].max() + diameter)


def _on_a_grid(flux: oxygen.PlasmaFlux, x_range: tuple[float, float], spacing_m: float) -> oxygen.PlasmaFlux:
    """The flux at one plasma cell per square of the grid, within the axial range."""
    inside = (flux.position_xr_m[:, 0] >= x_range[0]) & (flux.position_xr_m[:, 0] <= x_range[1])
    positions, vectors = flux.position_xr_m[inside], flux.flux_xr[inside]
    _, first = np.unique(np.floor(positions / spacing_m), axis=0, return_index=True)
    return oxygen.PlasmaFlux(positions[first], vectors[first])


def flux_arrows(results: Results, mesh: PolyMesh, time_dir: Path, dissolved_o2: np.ndarray, k: int, time_s: float,
                x_range: tuple[float, float]) -> tuple[renders.Arrows, str]:
    """Arrows of the O₂ flux in the plasma, in the frame of red cell k, and the caption saying what they are."""
    # The frame of the cell in view: what carries O₂ to it is the plasma's motion relative to it
    u_cell = float(np.interp(time_s, results.time_s, results.cells["velocity_x_m_s"][:, k]))
    velocity = read_internal_field(time_dir / "U", mesh.n_cells)
    flux = oxygen.plasma_o2_flux(mesh, dissolved_o2, velocity, oxygen.plasma_diffusivity(results), u_cell)
    spacing = 2 * local_radius(results.scene, np.array(x_range)).max() / ARROWS_ACROSS
    shown = _on_a_grid(flux, x_range, spacing)
    largest = float(np.linalg.norm(shown.flux_xr, axis=1).max()) if len(shown.flux_xr) else float("nan")
    caption = (f"Arrows: O₂ flux in the plasma J = a (U − U_cell eₓ) − D_plasma ∇a (convection relative to red "
               f"cell {k}, U_cell = {u_cell * 1e3:.3g} mm/s, plus diffusion; ∇a a least-squares gradient of the "
               f"plasma cell values), at one plasma cell per {spacing * 1e6:.2g} µm square, length ∝ |J|, "
               f"longest {largest:.3g} mol/(m² s).")
    return renders.Arrows(shown.position_xr_m, shown.flux_xr, longest_m=0.9 * spacing), caption


def render_oxygen(results: Results, label: str, out_dir: Path, positions_m: list[float] | None) -> CaseRenders:
    """SO₂ and PO₂ on the meridian section around the middle red cell, with O₂ flux arrows in the plasma."""
    out = CaseRenders(label)
    mech = oxygen.case_mechanism(results)
    k = oxygen.middle_cell(results)
    out_dir.mkdir(parents=True, exist_ok=True)
    constants: dict[Path, PolyMesh] = {}
    for i, profile in enumerate(oxygen_profiles(results, positions_m)):
        where = f"t = {profile.time_s * 1e3:.4g} ms, cells at x = {profile_position(profile) * 1e6:.2f} µm"
        owner, time_dir = RbcCase(results.case).locate_time(profile.source) or (results.case, results.case / profile.source)
        try:
            if owner not in constants:
                constants[owner] = mesh_at(owner, None)
            mesh = mesh_at(owner, time_dir if profile.time_s > 0 else None, constants[owner])
            fields = oxygen.read_species_fields(time_dir, mech, mesh.n_cells)
            if not (time_dir / "U").is_file():
                raise FileNotFoundError(f"{time_dir}: no velocity U written")
        except FileNotFoundError as exc:  # e.g. t = 0, where rbcFoam makes the initial state itself
            out.notes.append(f"{where}: {exc}: no oxygen renders")
            continue
        try:
            so2 = oxygen.hemoglobin_saturation(fields, mech)
            po2_mmHg = oxygen.partial_pressure_Pa(fields[oxygen.DISSOLVED_O2_FIELD], mech) / MMHG_PA
            x_range = cell_view_range(results, profile, k)
            # ASCII names: VTK's font has no subscript two
            section = renders.meridian_section(mesh, {"SO2 [-]": so2, "PO2 [mmHg]": po2_mmHg}).within(*x_range)
            arrows, arrow_text = flux_arrows(results, mesh, time_dir, fields[oxygen.DISSOLVED_O2_FIELD], k,
                                             profile.time_s, x_range)
            outlines = outer_membrane_profiles(mesh)
            wall = _wall(results, x_range)
            so2_text = (f"SO₂ = Σ nᵢ hᵢ / ({oxygen.sites_per_tetramer(mech)} Σ hᵢ) per cytosol cell from the "
                        "hemoglobin species (grey: no hemoglobin)")
            # SO₂ spans a few tenths at most, a few 1e-4 in a short run: fixed decimals on its bar
            for field_name, stem, cmap, bar_format, what in (
                    ("SO2 [-]", "slice_so2", "plasma", "%.4f", so2_text),
                    ("PO2 [mmHg]", "slice_po2", "viridis", "%.3g", "PO₂ = a/β from the dissolved O₂ a")):
                png = out_dir / f"{stem}_{i}.png"
                renders.render_meridian_slice(section, field_name, outlines, png, wall, cmap=cmap, arrows=arrows,
                                              bar_format=bar_format,
                                              title=f"{label}: {field_name} around red cell {k}, {where}")
                out.images.append(Render(png, f"Meridian section around the middle red cell (cell {k}; {where}) "
                                              f"coloured by {what}; black: outer membrane; grey line: capillary "
                                              f"wall. {arrow_text}"))
        except Exception as exc:  # a render failing must not lose the figures; say why on the page
            out.notes.append(f"{where}: oxygen render failed: {type(exc).__name__}: {exc}")
            print(f"foamrbc report: {label}: oxygen render at {where} failed: {exc}", file=sys.stderr)
    if not out.images and not out.notes:
        out.notes.append("no written time with membrane profiles: no oxygen renders")
    return out


# -- the page -------------------------------------------------------------------------


def _fmt(value: float, digits: int = 4) -> str:
    return "–" if value is None or not np.isfinite(value) else f"{value:.{digits}g}"


def _case_row(c: plots.CaseSeries) -> str:
    r = c.results
    last_pos = np.nanmean(r.cells["centroid_x_m"][-1]) * 1e6 if r.n_cells else float("nan")
    status = r.run_status
    status_text = f"{status['state']} at t = {status['time_s']:g} s: {status['reason']}" if status else "–"
    cells = [c.label, r.scene.get("scene", "?"), str(r.n_cells), str(r.n_steps), _fmt(r.time_s[-1] * 1e3),
             _fmt(last_pos), status_text, r.versions.get("foamrbc", "?"), r.versions.get("openfoam", "?"),
             r.versions.get("solver_build_hash", "?")]
    return "<tr>" + "".join(f"<td>{html.escape(x)}</td>" for x in cells) + "</tr>"


def _notes(cases: list[plots.CaseSeries]) -> list[str]:
    notes = []
    for c in cases:
        r = c.results
        if not r.has_camera:
            notes.append(f"{c.label}: no camera recorded (m_c, U_c): positions are mesh (lab) coordinates")
        if not r.has_oxygen:
            notes.append(f"{c.label}: no oxygen in this case (no SO₂)")
        for t, reason in r.remesh_events:
            notes.append(f"{c.label}: remeshed at t = {t:g} s: {reason}")
    return notes


def _image(path: Path, root: Path, caption: str) -> str:
    src = html.escape(path.relative_to(root).as_posix())
    return (f'<figure><a href="{src}"><img src="{src}" alt="{html.escape(caption)}"></a>'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


_STYLE = """
body { font-family: sans-serif; margin: 2em; max-width: 1400px; color: #222; }
table { border-collapse: collapse; font-size: 0.9em; }
td, th { border: 1px solid #bbb; padding: 0.3em 0.6em; text-align: left; }
figure { display: inline-block; margin: 0.5em; max-width: 46%; vertical-align: top; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #444; }
"""


def _oxygen_section(series: list[plots.CaseSeries], out_dir: Path, positions_m: list[float] | None) -> list[str]:
    """The SO₂ figure over all cases and the oxygen renders of each species case; nothing without species."""
    if not any(c.results.has_oxygen for c in series):
        return []
    parts = ["<h2>Oxygen</h2>"]
    for spec in plots.OXYGEN_FIGURES:
        png = plots.save_figure(spec.make(series), out_dir / "figures" / f"{spec.name}.png")
        parts.append(_image(png, out_dir, spec.caption))
    for c in series:
        if not c.results.has_oxygen:
            continue
        done = render_oxygen(c.results, c.label, out_dir / "renders" / _file_stem(c.label), positions_m)
        parts.append(f"<h3>{html.escape(c.label)}: SO₂ and PO₂</h3>")
        parts += [_image(im.path, out_dir, im.caption) for im in done.images]
        parts += [f"<p class='note'>{html.escape(n)}</p>" for n in done.notes]
    return parts


def write_report(cases: list[Path], out_dir: Path | None = None, positions_m: list[float] | None = None) -> Path:
    """Write ``index.html`` with figures and renders of ``cases``; returns the path of index.html.

    ``out_dir`` defaults to ``CASE/report`` for one case and ``./report`` for several.
    ``positions_m``: cell positions [m] near which to render (default: first, middle, last output).
    """
    if not cases:
        raise FoamrbcError("no case given to report on")
    cases = [Path(c) for c in cases]
    results = [case_results(c) for c in cases]
    if out_dir is None:
        out_dir = cases[0] / "report" if len(cases) == 1 else Path.cwd() / "report"
    out_dir = Path(out_dir)
    (out_dir / "figures").mkdir(parents=True, exist_ok=True)
    series = [plots.CaseSeries(label, r, derive(r)) for label, r in zip(_labels(cases), results)]

    figure_html = []
    for spec in plots.FIGURES:
        if not spec.applies(series):
            continue
        png = plots.save_figure(spec.make(series), out_dir / "figures" / f"{spec.name}.png")
        figure_html.append(_image(png, out_dir, spec.caption))

    oxygen_html = _oxygen_section(series, out_dir, positions_m)

    render_html = []
    for c in series:
        done = render_case(c.results, c.label, out_dir / "renders" / _file_stem(c.label), positions_m)
        render_html.append(f"<h3>{html.escape(c.label)}</h3>")
        render_html += [_image(im.path, out_dir, im.caption) for im in done.images]
        render_html += [f"<p class='note'>{html.escape(n)}</p>" for n in done.notes]

    header = ["case", "scene", "red cells", "steps", "simulated time [ms]", "last mean position [µm]",
              "solver stop", "foamrbc", "OpenFOAM", "solver build"]
    now = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>foamrbc report: {html.escape(', '.join(c.label for c in series))}</title>
<style>{_STYLE}</style></head>
<body>
<h1>foamrbc report</h1>
<p>{html.escape(', '.join(c.label for c in series))} &middot; written {now} by foamrbc {html.escape(__version__)}.
Series from each case's <code>{RESULTS_FILE}</code> (layout: docs/reference/results-h5.md).</p>
<h2>Cases</h2>
<table><tr>{''.join(f'<th>{html.escape(h)}</th>' for h in header)}</tr>
{''.join(_case_row(c) for c in series)}
</table>
<ul>{''.join(f'<li>{html.escape(n)}</li>' for n in _notes(series))}</ul>
<h2>Figures</h2>
{''.join(figure_html)}
<h2>Renders</h2>
{''.join(render_html)}
{''.join(oxygen_html)}
</body></html>
"""
    index = out_dir / "index.html"
    index.write_text(page, encoding="utf-8")
    return index
