"""The seed's camera-vs-standard-ALE comparison: the same cell and numerics, camera window against
the full-length mesh (``bottleneck-camera`` and ``bottleneck-ale``).

Reads two finished (or stopped) cases' ``steps.csv`` and prints
  * where and why the standard-ALE run stopped (its status), and the camera run's extent;
  * over the ALE run's steps while its mesh quality was within the scene's limits (it stops at
    the first step past them), the largest differences of the two runs' cell position
    and aspect ratio L/D, the camera's interpolated linearly in time onto the ALE's step times:
    relative to the distance travelled and to L/D, against the issue's 2 %; and L/D at the same
    position of the cell (the camera's interpolated onto the ALE's positions), which a lag in
    time does not enter;
  * mesh quality at matching positions: the camera's largest non-orthogonality over the ALE
    run's span and the ALE's at its end; the mean non-orthogonality of both against position,
    and the seed's own measure, the mean COMSOL 3.3a element quality (mean_element_quality:
    it sees a cell's stretch, which the faces' angles do not), each with the slope and R^2 of a
    straight line through it (the seed: the standard ALE's mean quality falls linearly with the
    cell's position, the camera's depends only on the radius).
The seed's "mesh qualities" figure is `foamrbc report CAMERA ALE` (mesh quality against position).

    .venv/bin/python benchmarks/camera_vs_ale.py CAMERA_CASE ALE_CASE

Make and run the cases with benchmarks/camera_transit.py (``--scene bottleneck-camera`` and
``--scene bottleneck-ale``), which resumes a killed run.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from foamrbc.scene import load_scene
from foamrbc.case.rbc_case import RbcCase

UM = 1e-6


def series(case: Path) -> dict[str, np.ndarray]:
    rows = RbcCase(case).steps()
    if not rows:
        raise SystemExit(f"{case}: no step in steps.csv yet")
    keys = ["time_s", "centroid_x_m_0", "aspect_ratio_0", "max_non_orthogonality_deg", "max_skewness"]
    # recorded since the columns were added
    keys += [k for k in ("mean_non_orthogonality_deg", "mean_element_quality") if k in rows[0]]
    return {k: np.array([float(r[k]) for r in rows]) for k in keys}


def linear_fit(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Slope of the least-squares line y(x) and its coefficient of determination R^2."""
    slope, intercept = np.polyfit(x, y, 1)
    residual = y - (slope * x + intercept)
    return float(slope), float(1 - residual.var() / y.var()) if y.var() > 0 else 1.0


def status(case: Path) -> str:
    path = case / "postProcessing" / "rbcFoam" / "status"
    return " ".join(path.read_text().split()) if path.is_file() else "(no status: still running?)"


def compare(camera: dict[str, np.ndarray], ale: dict[str, np.ndarray], x0: float, limits: dict) -> dict[str, float]:
    """Largest relative differences over the ALE steps within the quality limits that the camera
    run also covers (the step that crossed a limit, where the ALE run stopped, is left out)."""
    t = ale["time_s"]
    covered = ((t <= camera["time_s"][-1]) & (ale["max_non_orthogonality_deg"] <= limits["max_non_orthogonality_deg"])
               & (ale["max_skewness"] <= limits["max_skewness"]))
    t = t[covered]
    x_cam = np.interp(t, camera["time_s"], camera["centroid_x_m_0"])
    ld_cam = np.interp(t, camera["time_s"], camera["aspect_ratio_0"])
    x_ale, ld_ale = ale["centroid_x_m_0"][covered], ale["aspect_ratio_0"][covered]
    # the same comparison at the same position: where L/D rises steeply with x (the throat's
    # entrance) a lag of the one run behind the other is a difference of L/D in time, not of shape
    ld_cam_at_x = np.interp(x_ale, camera["centroid_x_m_0"], camera["aspect_ratio_0"])
    travelled = np.maximum(x_ale - x0, 1e-3 * UM)
    # the first steps' travel is sub-micron: relative position differences there are noise, so the
    # displacement comparison starts once the cell has moved 1 um
    moved = x_ale - x0 > 1 * UM
    return {
        "steps": int(covered.sum()),
        "until_s": float(t[-1]),
        "displacement": float(np.max(np.abs(x_cam - x_ale)[moved] / travelled[moved])) if moved.any() else float("nan"),
        "position_um": float(np.max(np.abs(x_cam - x_ale)) / UM),
        "aspect_ratio": float(np.max(np.abs(ld_cam - ld_ale) / ld_ale)),
        "aspect_ratio_at_position": float(np.max(np.abs(ld_cam_at_x - ld_ale) / ld_ale)),
        "ld_end": (float(ld_cam[-1]), float(ld_ale[-1])),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("camera", type=Path)
    parser.add_argument("ale", type=Path)
    args = parser.parse_args()
    camera, ale = series(args.camera), series(args.ale)
    # both start from the same cell: its centroid one step before the first row is within a step's
    # travel of the first row's, so the first ALE row stands in for the start
    x0 = ale["centroid_x_m_0"][0]
    print(f"camera: t 0 -> {camera['time_s'][-1]:.4g} s, cell {camera['centroid_x_m_0'][0] / UM:.1f} -> "
          f"{camera['centroid_x_m_0'][-1] / UM:.1f} um, {len(camera['time_s'])} steps; {status(args.camera)}")
    print(f"ALE:    t 0 -> {ale['time_s'][-1]:.4g} s, cell {ale['centroid_x_m_0'][0] / UM:.1f} -> "
          f"{ale['centroid_x_m_0'][-1] / UM:.1f} um, {len(ale['time_s'])} steps; {status(args.ale)}")
    print(f"ALE at its last step: max non-orthogonality {ale['max_non_orthogonality_deg'][-1]:.1f} deg, "
          f"max skewness {ale['max_skewness'][-1]:.2f}")
    d = compare(camera, ale, x0, load_scene(args.ale / "scene.yaml")["quality"])
    print(f"over the {d['steps']} ALE steps to t = {d['until_s']:.4g} s (quality within the limits):")
    print(f"  position: max |x_camera - x_ALE| {d['position_um']:.3f} um, "
          f"{100 * d['displacement']:.2f} % of the distance travelled (once > 1 um)")
    print(f"  L/D: max relative difference {100 * d['aspect_ratio']:.2f} %; at the end {d['ld_end'][0]:.4f} "
          f"(camera) vs {d['ld_end'][1]:.4f} (ALE); at the same position of the cell "
          f"{100 * d['aspect_ratio_at_position']:.2f} %")
    span = camera["time_s"] <= d["until_s"]
    print(f"  camera's max non-orthogonality over that time {camera['max_non_orthogonality_deg'][span].max():.1f} deg "
          f"(remeshed when above its limit)")
    for name, run in (("camera", camera), ("ALE", ale)):
        within = run["time_s"] <= d["until_s"]
        x = run["centroid_x_m_0"][within] / UM
        for key, what, unit in (("mean_non_orthogonality_deg", "mean non-orthogonality", " deg"),
                                ("mean_element_quality", "mean element quality (the seed's)", "")):
            if key not in run:
                print(f"  {name}: no {what} recorded (a run from before the column)")
                continue
            y = run[key][within]
            slope, r2 = linear_fit(x, y)
            print(f"  {name}: {what} {y[0]:.4g} -> {y[-1]:.4g}{unit} (range {y.min():.4g} .. {y.max():.4g}); "
                  f"against position {100 * slope:.4g}{unit} per 100 um, R^2 {r2:.3f}")


if __name__ == "__main__":
    main()
