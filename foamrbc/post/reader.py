"""Reading ``CASE/results.h5`` into numpy: :func:`load`.

Everything is read into memory and the file closed again at once, so a report
never holds the file while a run appends to it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np
import yaml

from ..errors import FoamrbcError
from . import schema


@dataclass(frozen=True)
class ProfileSet:
    """Membrane meridian profiles of all cells at one output time."""

    time_s: float
    cells: list[np.ndarray]  # per cell an (M, 2) array of (x [m], r [m])
    source: str = ""  # the time directory it came from


@dataclass
class Results:
    """The contents of one results.h5. Series names carry their unit (``time_s``, ``p_inlet_Pa``)."""

    case: Path
    scene: dict
    versions: dict[str, str]
    steps: dict[str, np.ndarray]  # case-level series, each (N,)
    cells: dict[str, np.ndarray]  # per-cell series, each (N, K)
    units: dict[str, str]  # series name -> SI unit ("1": dimensionless)
    profiles: list[ProfileSet] = field(default_factory=list)  # in time order
    remesh_events: list[tuple[float, str]] = field(default_factory=list)  # (time [s], reason)
    run_status: dict | None = None  # {"state", "time_s", "reason"} of the solver's last stop
    attrs: dict = field(default_factory=dict)

    @property
    def n_steps(self) -> int:
        return len(self.steps.get("time_s", ()))

    @property
    def n_cells(self) -> int:
        return max((a.shape[1] for a in self.cells.values()), default=0)

    @property
    def time_s(self) -> np.ndarray:
        return self.steps["time_s"]

    @property
    def has_oxygen(self) -> bool:
        """A species run: rbcFoam wrote the cells' SO₂ (so2_k)."""
        return "so2" in self.cells

    @property
    def has_camera(self) -> bool:
        return "camera_position_m" in self.steps

    @property
    def label(self) -> str:
        return self.case.name or str(self.case)


def _as_str(value) -> str:
    return value.decode() if isinstance(value, bytes) else str(value)


def load(case: Path | str) -> Results:
    """Read a case's results.h5 (``case`` is the case directory or the file itself)."""
    case = Path(case)
    path = case if case.suffix == ".h5" else case / schema.RESULTS_FILE
    case_dir = path.parent
    if not path.is_file():
        raise FoamrbcError(f"{case_dir}: no results ({schema.RESULTS_FILE} not found); run the case with "
                           f"`foamrbc run {case_dir}` first")
    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        raise FoamrbcError(f"{path}: not a readable HDF5 file ({exc})") from None
    with f:
        if _as_str(f.attrs.get("schema", "")) != schema.SCHEMA:
            raise FoamrbcError(f"{path}: not a foamrbc results file (schema attribute missing)")
        steps_group, cells_group = f[schema.STEPS], f[schema.CELLS]
        # Only the first n_steps rows are complete (the count is written last)
        n = int(steps_group.attrs["n_steps"])
        steps, cells, units = {}, {}, {}
        for name, ds in steps_group.items():
            if isinstance(ds, h5py.Dataset):
                steps[name] = ds[:n]
                units[name] = _as_str(ds.attrs.get("units", schema.units_of(name)))
        for name, ds in cells_group.items():
            cells[name] = ds[:n]
            units[name] = _as_str(ds.attrs.get("units", schema.units_of(name)))
        profiles = []
        for g in f[schema.PROFILES].values():
            n_cells = sum(1 for key in g if key.startswith("cell_"))
            profiles.append(ProfileSet(float(g.attrs["time_s"]), [g[f"cell_{k}"][:] for k in range(n_cells)],
                                       _as_str(g.attrs.get("source", ""))))
        profiles.sort(key=lambda p: p.time_s)
        events = f[schema.REMESH_EVENTS]
        remesh = [(float(t), _as_str(r)) for t, r in zip(events["time_s"][:], events["reason"][:])]
        status = None
        if schema.RUN_STATUS in f:
            a = f[schema.RUN_STATUS].attrs
            status = {"state": _as_str(a["state"]), "time_s": float(a["time_s"]), "reason": _as_str(a["reason"])}
        versions = {k: _as_str(v) for k, v in f[schema.VERSIONS].attrs.items()}
        scene_yaml = _as_str(f[schema.SCENE][()])
        attrs = {k: (_as_str(v) if isinstance(v, (bytes, str)) else v) for k, v in f.attrs.items()}

    return Results(case_dir, _scene(scene_yaml, case_dir), versions, steps, cells, units, profiles, remesh,
                   status, attrs)


def _scene(scene_yaml: str, case_dir: Path) -> dict:
    from ..errors import SceneError
    from ..scene import resolve

    raw = yaml.safe_load(scene_yaml) or {}
    try:
        return resolve(raw, base_dir=case_dir)
    except SceneError:
        # A scene written by another foamrbc version may not validate here; its
        # values are still what the run used
        return {**raw, "_base_dir": str(case_dir)}
