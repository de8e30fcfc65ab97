"""The study's table: one row per case, the scene's keys and the case's summary results as columns.

Written as ``DIR/study.parquet`` (Apache Parquet, through pyarrow): ``pandas.read_parquet(path)``
opens it as it is, with its column types (floats, integers, strings; missing values as nulls);
``xarray.Dataset.from_dataframe(df.set_index(swept_keys))`` makes the swept keys dimensions.
Parquet rather than HDF5 because the table is a flat table of mixed types: pandas writes HDF5
through PyTables in a layout of its own that h5py and xarray do not read as a table, while Parquet is
the common columnar format read by pandas, polars, DuckDB, R's arrow and Spark alike.

The table is always rebuilt from the cases themselves (``study.json`` for the list, each case's
``scene.yaml`` through :class:`RbcCase`, its ``results.h5`` brought up to date with its
``steps.csv``), never updated in place: delete it and ``foamrbc report DIR`` (or
:func:`write_table`) writes it again, identical. Columns, in order:

* ``case``; the swept keys (``capillary.radius_um``, ...); ``state`` (finished, failed,
  interrupted, not made) and ``reason``;
* the summary of :func:`foamrbc.post.summary.case_summary` (steps, simulated_time_s, distance_um,
  remeshes, solver_wall_time_s, L_D, U_cell_over_U_mean, excess_resistance_Pa_s_m3,
  relative_excess_resistance, volume_drift_max, area_drift_max, per section ``L_D@SECTION``, ...,
  and for oxygen scenes so2_095_distance_um, so2_095_time_s, so2_leaving_stretch, so2_final);
* ``sweep_wall_time_s``: the wall time of the sweep's tasks for the case (make-case and run,
  every attempt, from ``sweep-log.csv``);
* every other scene key as ``section.key``.
"""

from __future__ import annotations

import math
from pathlib import Path

from ..case.rbc_case import RbcCase
from ..errors import FoamrbcError
from .execute import case_dir, read_log, read_study_record, scene_file

TABLE_FILE = "study.parquet"


def case_state(rbc: RbcCase) -> tuple[str, str]:
    """(state, reason) of a case: finished, failed (with the reason recorded), interrupted or not made."""
    if rbc.finished() is not None:
        return "finished", ""
    if rbc.failure() is not None:
        return "failed", rbc.failure()
    if rbc.is_made():
        return "interrupted" if rbc.step_count() or (rbc.path / "results.h5").exists() else "not run", ""
    return "not made", ""


def _flat_scene(scene: dict) -> dict[str, object]:
    out = {}
    for section, content in scene.items():
        if section.startswith("_") or not isinstance(content, dict):
            continue
        for key, value in content.items():
            if value is None or isinstance(value, (bool, int, float, str)):
                out[f"{section}.{key}"] = value
    return out


def _results(path: Path) -> dict[str, float]:
    from ..post.reader import load
    from ..post.results import results_path, sync_from_steps_csv
    from ..post.summary import case_summary

    rbc = RbcCase(path)
    if rbc.steps_csv.is_file():
        sync_from_steps_csv(path)
    if not results_path(path).is_file():
        return {}
    return case_summary(load(path))


def study_rows(study: Path) -> list[dict]:
    """One dict per case of the study, in the study's order (see the module's docstring)."""
    import yaml

    from ..scene import resolve

    record = read_study_record(study)
    walls: dict[str, float] = {}
    for line in read_log(study):
        if line["event"] in ("finished", "failed") and line["wall_s"]:
            walls[line["case"]] = walls.get(line["case"], 0.0) + float(line["wall_s"])
    rows = []
    for case in record["cases"]:
        name = case["name"]
        rbc = RbcCase(case_dir(study, name))
        if rbc.is_case():
            scene = rbc.scene
        else:
            scene = resolve(yaml.safe_load(scene_file(study, name).read_text()))
        flat = _flat_scene(scene)
        state, reason = case_state(rbc)
        row = {"case": name, **{k: flat.get(k, case["values"].get(k)) for k in record["keys"]},
               "state": state, "reason": reason}
        row.update(_results(rbc.path) if rbc.is_made() else {})
        row["sweep_wall_time_s"] = walls.get(name, math.nan)
        row.update({k: v for k, v in flat.items() if k not in row})
        rows.append(row)
    return rows


def study_frame(study: Path):
    """The table as a pandas DataFrame (built from the cases; see :func:`write_table`)."""
    import pandas as pd

    rows = study_rows(study)
    columns: list[str] = []
    for row in rows:  # the union of the rows' columns, first seen first (sections differ by profile)
        columns.extend(c for c in row if c not in columns)
    frame = pd.DataFrame(rows, columns=columns)
    for column in frame.columns:  # a column of numbers with gaps: floats with NaN, not objects
        if frame[column].dtype == object and frame[column].map(lambda v: v is None or isinstance(v, (int, float))
                                                               and not isinstance(v, bool)).all():
            frame[column] = frame[column].astype(float)
    return frame


def write_table(study: Path) -> Path:
    """Rebuild ``DIR/study.parquet`` from the cases (written aside, then renamed into place)."""
    study = Path(study)
    frame = study_frame(study)
    path = study / TABLE_FILE
    tmp = study / (TABLE_FILE + ".writing")
    try:
        frame.to_parquet(tmp, index=False)
    except ImportError as exc:
        raise FoamrbcError(f"writing {path} needs pyarrow ({exc}); pip install pyarrow") from None
    tmp.replace(path)
    return path


def read_table(study: Path):
    """The study's table as a pandas DataFrame (``pandas.read_parquet`` of ``DIR/study.parquet``)."""
    import pandas as pd

    path = Path(study) / TABLE_FILE
    if not path.is_file():
        raise FoamrbcError(f"{path} not found; run the study with `foamrbc sweep` or rebuild it with `foamrbc report {study}`")
    return pd.read_parquet(path)
