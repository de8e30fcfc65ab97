"""Reading rbcFoam's per-step record, ``postProcessing/rbcFoam/steps.csv``, while it is being written.

rbcFoam appends one line per converged step and flushes it, so the file can be
read at any moment; the only line that can be incomplete is the last one (the
solver was writing it, or was killed while writing it). A line counts as a
completed step only when it ends with a newline, has as many fields as the
header and every field is a number: anything else is the step in progress and
is left for the next read.
"""

from __future__ import annotations

import math
from pathlib import Path

STEPS_CSV = Path("postProcessing") / "rbcFoam" / "steps.csv"


def steps_csv_path(case_dir: Path | str) -> Path:
    return Path(case_dir) / STEPS_CSV


def _parse_line(line: str, width: int) -> list[float] | None:
    fields = line.split(",")
    if len(fields) != width:
        return None
    try:
        values = [float(f) for f in fields]
    except ValueError:
        return None
    # float() accepts 'nan'/'inf'; a diverging step is not written by rbcFoam, so
    # a non-finite time can only be garbage from an interrupted write
    if not math.isfinite(values[0]):
        return None
    return values


def read_steps_csv(path: Path | str) -> tuple[list[str], list[list[float]]]:
    """Header and the completed rows of a steps.csv (an absent or empty file has none)."""
    path = Path(path)
    if not path.is_file():
        return [], []
    text = path.read_text(errors="replace")
    lines = text.split("\n")
    # The piece after the last newline has no newline yet: a line being written
    complete, _in_progress = lines[:-1], lines[-1]
    if not complete:
        return [], []
    header = [h.strip() for h in complete[0].split(",")]
    rows = []
    for line in complete[1:]:
        if not line.strip():
            continue
        values = _parse_line(line, len(header))
        if values is None:
            # Only the last line may legitimately be cut; a bad line inside the
            # file means it is not what rbcFoam writes: stop rather than guess
            break
        rows.append(values)
    return header, rows


def read_last_step(path: Path | str) -> dict[str, float] | None:
    """The last completed row as ``{column: value}`` (None before the first), parsing only it: the
    run's progress asks for it after every step."""
    path = Path(path)
    if not path.is_file():
        return None
    complete = path.read_text(errors="replace").split("\n")[:-1]  # the last piece is being written
    if len(complete) < 2:
        return None
    header = [h.strip() for h in complete[0].split(",")]
    for line in reversed(complete[1:]):
        values = _parse_line(line, len(header)) if line.strip() else None
        if values is not None:
            return dict(zip(header, values))
    return None


def read_step_dicts(path: Path | str) -> list[dict[str, float]]:
    """The completed rows as ``{column: value}``, as :meth:`ResultsWriter.append_steps` takes them."""
    header, rows = read_steps_csv(path)
    return [dict(zip(header, row)) for row in rows]


def solver_wall_time(rows) -> float:
    """rbcFoam's wall time over steps.csv rows (any mapping with ``wall_time_s``): the column
    restarts from zero at each rbcFoam start (remesh, resume), so it is summed step by step."""
    total, previous = 0.0, 0.0
    for row in rows:
        now = float(row["wall_time_s"])
        total += now - previous if now >= previous else now
        previous = now
    return total
