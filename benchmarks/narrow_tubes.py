"""The model against red cells measured in glass tubes about their own size (docs/validation/narrow-tubes.md).

    foamrbc sweep narrow-tubes -o runs/narrow-tubes
    foamrbc sweep hochmuth-tubes -o runs/hochmuth-tubes
    .venv/bin/python benchmarks/narrow_tubes.py runs/narrow-tubes runs/hochmuth-tubes [--figures docs/figures]

with the area term beside them (docs/validation/area-keeping.md):

    foamrbc sweep benchmarks/sweeps/narrow-tubes-area.yaml -o runs/narrow-tubes-area
    foamrbc sweep benchmarks/sweeps/hochmuth-tubes-area.yaml -o runs/hochmuth-tubes-area
    .venv/bin/python benchmarks/narrow_tubes.py runs/narrow-tubes runs/hochmuth-tubes runs/*-area

Reads the studies (any case still running or failed is listed, not used) and the measurements shipped
in foamrbc/validation/data, prints the page's tables in markdown and draws its three figures:

* cell length against cell velocity, Tomaiuolo et al. 2009 Fig. 4 (6.6 and 4.7 um tubes, mean and
  error bar of the cells in each velocity class): the measured mean and bar ends interpolated at the
  model's velocity (linearly in log v, as the figure's axis), the relative difference and whether the
  model lies inside the bar; a model velocity outside the measured range is not compared;
* the same against Hochmuth et al. 1970 Fig. 6 (single cells in tubes of 4.5-10.7 um, the one
  nearest the model's within 0.25 um): the mean and standard deviation of the cells whose velocity
  is within a factor 2 of the model's, where the model's lies inside the tube's measured range;
* cell velocity against the pressure gradient, Tomaiuolo et al. 2009 Fig. 6: for a dilute suspension
  dP/L = 8 mu U_mean / R^2, so v_cell = (U_cell/U_mean) R^2 / (8 mu) dP/L; the measured slope (least
  squares through the origin) against the model's at the scene's medium viscosity, and the medium
  viscosity that the measured slope and the model's U_cell/U_mean imply (the paper's medium is not in
  any source found: this is what the data say about it, not a validation).

The model's values are the last step's (the shape settled in the tube: the table gives the change of
L over the last 20 um of travel), the Evans-Fung cell, for each membrane of the study.
"""

from __future__ import annotations

import argparse
import math
from importlib.resources import files
from pathlib import Path

import numpy as np
import pandas as pd

from foamrbc.post.derived import derive
from foamrbc.post.reader import load
from foamrbc.post.oxygen import middle_cell
from foamrbc.study.execute import case_dir
from foamrbc.study.table import study_frame

UM = 1e-6
DATA = files("foamrbc.validation") / "data"
#: Hochmuth's single cells counted as "at the model's velocity": within this factor of it (his cells are
#: few per tube, 4-23, spread over 0.03-1.9 mm/s)
HOCHMUTH_WINDOW = 2.0
#: the settled length is checked over this much travel before the end [um]
SETTLING_CHECK_UM = 20.0
#: a Hochmuth tube is compared with a model tube this close in diameter [um]
HOCHMUTH_NEAREST_UM = 0.25
HOCHMUTH_TUBES = (4.5, 6.2, 6.7, 7.6, 8.0, 8.5, 9.7, 10.7)
#: Tomaiuolo et al. 2009's tubes
TOMAIUOLO_TUBES = (6.6, 4.7)
MMHG_PER_MM = 133.322e3  # Pa/m
#: a membrane is its mu0 and, with the area term, its K_a = K h0
MEMBRANE_HEADER = "membrane (mu0 in uN/m)"
STYLES = ("-s", "--^", "-.o", ":d")


def read(name: str) -> pd.DataFrame:
    return pd.read_csv(DATA / name, comment="#")


def tomaiuolo_lengths(diameter: float) -> pd.DataFrame:
    data = read(f"tomaiuolo2009_fig4_length_vs_velocity_D{diameter}um.csv")
    return data.assign(v_cell_m_s=data.v_cell_cm_per_s * 1e-2).sort_values("v_cell_m_s")


def settled_state(case: Path) -> tuple[float, float]:
    """(relative change of the middle cell's length over the last SETTLING_CHECK_UM of its travel,
    its membrane's outer area against the rest shape's at the last step, less 1)."""
    results = load(case)
    d = derive(results)
    k = middle_cell(results)
    x, length = d.cell_position_m[:, k], d.cell_length_m[:, k]
    earlier = np.searchsorted(x, x[-1] - SETTLING_CHECK_UM * UM)
    return float(length[-1] / length[min(earlier, len(x) - 1)] - 1), float(d.area_drift[-1, k])


def hochmuth_tube(diameter: float) -> float | None:
    nearest = min(HOCHMUTH_TUBES, key=lambda d: abs(d - diameter))
    return nearest if abs(nearest - diameter) <= HOCHMUTH_NEAREST_UM else None


def model_points(studies: list[Path]) -> tuple[pd.DataFrame, pd.DataFrame]:
    frames = []
    for study in studies:
        frame = study_frame(study)
        frames.append(frame.assign(case_path=[case_dir(study, name) for name in frame.case]))
    frame = pd.concat(frames, ignore_index=True)
    done = frame[frame.state == "finished"].copy()
    rest = frame[frame.state != "finished"][["case", "state", "reason"]]
    done["D_um"] = (2 * done["capillary.radius_um"]).round(2)
    done["mu0_uN_m"] = (done["membrane.shear_modulus_Pa"] * done["membrane.thickness_um"]).round(2)
    # studies made before the area term have no such column: the seed's solid
    area = done.get("membrane.area_modulus_Pa", pd.Series(0.0, index=done.index)).fillna(0.0)
    done["Ka_mN_m"] = (area * done["membrane.thickness_um"] * 1e-3).round(3)
    done["membrane"] = [f"mu0 {mu0:g}" if ka == 0 else f"mu0 {mu0:g}, K_a {ka:g} mN/m"
                        for mu0, ka in zip(done.mu0_uN_m, done.Ka_mN_m)]
    done["v_cell_m_s"] = done["U_cell_m_s"]
    done["length_um"] = done["cell_length_m"] / UM
    done["settling"], done["area_drift_last"] = zip(*(settled_state(path) for path in done.case_path))
    return done.sort_values(["D_um", "mu0_uN_m", "Ka_mN_m", "v_cell_m_s"]), rest


def interpolate_log_v(data: pd.DataFrame, v: float, column: str) -> float:
    lv = np.log(data.v_cell_m_s.to_numpy())
    if not lv[0] <= math.log(v) <= lv[-1]:
        return math.nan
    return float(np.interp(math.log(v), lv, data[column].to_numpy()))


def tomaiuolo_table(model: pd.DataFrame) -> tuple[str, list[float]]:
    lines = [f"| D | {MEMBRANE_HEADER} | U mean | v_cell [cm/s] | L model [um] | L measured [bar] [um] | "
             "difference | in bar | L/D | area change: last step (max) | L change, last 20 um | remeshes |",
             "|---|---:|---:|---:|---:|---|---:|---|---:|---:|---:|---:|"]
    differences = []
    for _, m in model[model.D_um.isin(TOMAIUOLO_TUBES)].iterrows():
        data = tomaiuolo_lengths(m.D_um)
        mean, low, high = (interpolate_log_v(data, m.v_cell_m_s, c)
                           for c in ("length_um", "length_low_um", "length_high_um"))
        if math.isnan(mean):
            measured, diff, inside = "outside the measured velocities", "", ""
        else:
            measured = f"{mean:.2f} [{low:.2f}, {high:.2f}]"
            differences.append(m.length_um / mean - 1)
            diff = f"{100 * differences[-1]:+.1f} %"
            inside = "yes" if low <= m.length_um <= high else "no"
        lines.append(f"| {m.D_um:g} µm | {m.membrane} | {1e3 * m['flow.mean_velocity_m_s']:g} mm/s | "
                     f"{100 * m.v_cell_m_s:.3f} | {m.length_um:.2f} | {measured} | {diff} | {inside} | "
                     f"{m.L_D:.3f} | {100 * m.area_drift_last:+.1f} % ({100 * m.area_drift_max:.1f} %) | "
                     f"{100 * m.settling:+.2f} % | "
                     f"{int(m.remeshes)} |")
    return "\n".join(lines), differences


def hochmuth_table(model: pd.DataFrame) -> str:
    data = read("hochmuth1970_fig6_length_vs_velocity.csv")
    data["v_cell_m_s"] = data.v_cell_mm_per_s * 1e-3
    lines = [f"| model D | Hochmuth D | {MEMBRANE_HEADER} | v_cell [mm/s] | L model [um] | cells within x{HOCHMUTH_WINDOW:g} of v | "
             "L measured, mean ± sd [um] | difference | within 1 sd |",
             "|---|---|---:|---:|---:|---:|---|---:|---|"]
    for _, m in model.iterrows():
        tube = hochmuth_tube(m.D_um)
        if tube is None:
            continue
        cells = data[data.D_tube_um == tube]
        if not cells.v_cell_m_s.min() <= m.v_cell_m_s <= cells.v_cell_m_s.max():
            lines.append(f"| {m.D_um:g} µm | {tube:g} µm | {m.membrane} | {1e3 * m.v_cell_m_s:.2f} | "
                         f"{m.length_um:.2f} | | outside the measured velocities | | |")
            continue
        near = cells[(cells.v_cell_m_s >= m.v_cell_m_s / HOCHMUTH_WINDOW)
                     & (cells.v_cell_m_s <= m.v_cell_m_s * HOCHMUTH_WINDOW)]
        if len(near) < 2:
            lines.append(f"| {m.D_um:g} µm | {tube:g} µm | {m.membrane} | {1e3 * m.v_cell_m_s:.2f} | "
                         f"{m.length_um:.2f} | {len(near)} | too few cells | | |")
            continue
        mean, sd = near.length_um.mean(), near.length_um.std(ddof=1)
        lines.append(f"| {m.D_um:g} µm | {tube:g} µm | {m.membrane} | {1e3 * m.v_cell_m_s:.2f} | "
                     f"{m.length_um:.2f} | {len(near)} | {mean:.2f} ± {sd:.2f} | "
                     f"{100 * (m.length_um / mean - 1):+.1f} % | {'yes' if abs(m.length_um - mean) <= sd else 'no'} |")
    return "\n".join(lines)


def pressure_table(model: pd.DataFrame) -> str:
    lines = [f"| D | {MEMBRANE_HEADER} | measured v/(dP/L) [cm/s per mmHg/mm] | model U_cell/U_mean | "
             "model v/(dP/L) at the scene's medium | medium viscosity the data imply [mPa s] |",
             "|---|---:|---:|---:|---:|---:|"]
    for (diameter, membrane), group in model[model.D_um.isin(TOMAIUOLO_TUBES)].groupby(["D_um", "membrane"]):
        data = read(f"tomaiuolo2009_fig6_velocity_vs_pressure_gradient_D{diameter}um.csv")
        g, v = data.dP_over_L_mmHg_per_mm.to_numpy(), data.v_cell_cm_per_s.to_numpy()
        measured = float(g @ v / (g @ g))  # cm/s per mmHg/mm
        ratio = float(group.U_cell_over_U_mean.mean())
        radius = diameter / 2 * UM
        mu = float(group["fluid.plasma_viscosity_Pa_s"].iloc[0])
        model_slope = ratio * radius**2 / (8 * mu) * MMHG_PER_MM * 100  # cm/s per mmHg/mm
        implied = ratio * radius**2 / (8 * measured / 100 / MMHG_PER_MM)
        lines.append(f"| {diameter:g} µm | {membrane} | {measured:.4f} | {ratio:.3f} (±{group.U_cell_over_U_mean.std():.3f}) | "
                     f"{model_slope:.4f} | {1e3 * implied:.2f} |")
    return "\n".join(lines)


def area_term_table(model: pd.DataFrame) -> str:
    """Each case with the area term beside the same tube, flow and mu0 without it."""
    lines = ["| D | U mean | mu0 [uN/m] | K_a [mN/m] | L [um]: without, with | L/D: without, with | "
             "v_cell [mm/s]: without, with | area change, last step (max): without | with |",
             "|---|---:|---:|---:|---|---|---|---:|---:|"]
    keys = ["D_um", "flow.mean_velocity_m_s", "mu0_uN_m"]
    plain = model[model.Ka_mN_m == 0].set_index(keys)
    for _, m in model[model.Ka_mN_m > 0].iterrows():
        key = tuple(m[k] for k in keys)
        if key not in plain.index:
            continue
        p = plain.loc[[key]].iloc[0]
        lines.append(f"| {m.D_um:g} µm | {1e3 * key[1]:g} mm/s | {m.mu0_uN_m:g} | {m.Ka_mN_m:g} | "
                     f"{p.length_um:.2f}, {m.length_um:.2f} ({100 * (m.length_um / p.length_um - 1):+.1f} %) | "
                     f"{p.L_D:.3f}, {m.L_D:.3f} | {1e3 * p.v_cell_m_s:.3f}, {1e3 * m.v_cell_m_s:.3f} | "
                     f"{100 * p.area_drift_last:+.1f} % ({100 * p.area_drift_max:.1f} %) | "
                     f"{100 * m.area_drift_last:+.2f} % ({100 * m.area_drift_max:.2f} %) |")
    return "\n".join(lines)


def _save(fig, ax, xlabel: str, ylabel: str, path: Path) -> Path:
    import matplotlib.pyplot as plt

    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def figures(model: pd.DataFrame, out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    hochmuth = read("hochmuth1970_fig6_length_vs_velocity.csv")
    colours = {6.6: "tab:blue", 4.7: "tab:red"}
    paths = []
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for diameter, colour in colours.items():
        data = tomaiuolo_lengths(diameter)
        ax.errorbar(data.v_cell_cm_per_s, data.length_um,
                    yerr=[data.length_um - data.length_low_um, data.length_high_um - data.length_um],
                    fmt="o", color=colour, mfc="none" if diameter == 6.6 else colour, capsize=3,
                    label=f"Tomaiuolo 2009, D = {diameter} µm")
        near = hochmuth[hochmuth.D_tube_um == hochmuth_tube(diameter)]
        ax.plot(near.v_cell_mm_per_s / 10, near.length_um, "x", color=colour, alpha=0.4,
                label=f"Hochmuth 1970, D = {hochmuth_tube(diameter)} µm")
        for (membrane, group), style in zip(model[model.D_um == diameter].groupby("membrane"), STYLES):
            ax.plot(100 * group.v_cell_m_s, group.length_um, style, color=colour,
                    label=f"model, D = {diameter} µm, {membrane}")
    ax.set_xscale("log")
    paths.append(_save(fig, ax, "cell velocity [cm/s]", "cell length [µm]", out / "validation-narrow-tube-length.png"))

    fig, ax = plt.subplots(figsize=(6, 4))
    for diameter, colour in colours.items():
        data = read(f"tomaiuolo2009_fig6_velocity_vs_pressure_gradient_D{diameter}um.csv")
        ax.plot(data.dP_over_L_mmHg_per_mm, data.v_cell_cm_per_s, "o", color=colour,
                mfc="none" if diameter == 6.6 else colour, label=f"Tomaiuolo 2009, D = {diameter} µm")
        group = model[model.D_um == diameter]
        if len(group):
            mu = float(group["fluid.plasma_viscosity_Pa_s"].iloc[0])
            gradient = 8 * mu * group.v_cell_m_s / group.U_cell_over_U_mean / (diameter / 2 * UM) ** 2
            ax.plot(gradient / MMHG_PER_MM, 100 * group.v_cell_m_s, "s", color=colour, ms=8, alpha=0.6,
                    label=f"model, D = {diameter} µm (dilute: plasma dP/L)")
    paths.append(_save(fig, ax, "pressure gradient dP/L [mmHg/mm]", "cell velocity [cm/s]",
                       out / "validation-narrow-tube-pressure.png"))

    tubes = sorted(t for t in {hochmuth_tube(d) for d in model.D_um} if t is not None)
    fig, axes = plt.subplots(1, len(tubes), figsize=(3.2 * len(tubes), 3.6), sharey=True, squeeze=False)
    for ax, tube in zip(axes[0], tubes):
        near = hochmuth[hochmuth.D_tube_um == tube]
        ax.plot(near.v_cell_mm_per_s, near.length_um, "x", color="k", label=f"Hochmuth 1970, {tube} µm")
        for diameter, group in model[model.D_um.map(hochmuth_tube) == tube].groupby("D_um"):
            for (membrane, cells), style in zip(group.groupby("membrane"), STYLES):
                ax.plot(1e3 * cells.v_cell_m_s, cells.length_um, style, label=f"model {diameter:g} µm, {membrane}")
        ax.set_xlabel("cell velocity [mm/s]")
        ax.set_title(f"D = {tube} µm", fontsize=9)
        ax.legend(fontsize=6)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("cell length [µm]")
    fig.tight_layout()
    paths.append(out / "validation-hochmuth-length.png")
    fig.savefig(paths[-1], dpi=120)
    plt.close(fig)
    return paths


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("studies", type=Path, nargs="+",
                        help="the narrow-tubes and hochmuth-tubes study directories (foamrbc sweep -o DIR)")
    parser.add_argument("--figures", type=Path, default=None, help="draw the figures into this folder")
    args = parser.parse_args(argv)
    model, rest = model_points(args.studies)
    for _, r in rest.iterrows():
        print(f"not used: {r.case} ({r.state}{': ' + r.reason if r.reason else ''})")
    if model.empty:
        raise SystemExit(f"{', '.join(map(str, args.studies))}: no finished case yet")
    table, differences = tomaiuolo_table(model)
    print("### Cell length against velocity: Tomaiuolo et al. 2009, Fig. 4\n")
    print(table)
    if differences:
        print(f"\nlargest |difference| {100 * max(map(abs, differences)):.1f} %, "
              f"mean {100 * float(np.mean(differences)):+.1f} %")
    print("\n### Cell length against velocity: Hochmuth et al. 1970, Fig. 6 (nearest tube)\n")
    print(hochmuth_table(model))
    print("\n### Cell velocity against pressure gradient: Tomaiuolo et al. 2009, Fig. 6\n")
    print(pressure_table(model))
    if (model.Ka_mN_m > 0).any():
        print("\n### The membrane's area term against the seed's solid (same tube, flow and mu0)\n")
        print(area_term_table(model))
    if args.figures:
        args.figures.mkdir(parents=True, exist_ok=True)
        for path in figures(model, args.figures):
            print(f"\nwrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
