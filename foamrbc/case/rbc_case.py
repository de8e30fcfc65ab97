"""The case on disk, owned by one object: :class:`RbcCase`.

Every part of foamrbc that reads or edits a case goes through it: the resolved scene, the
written time directories (the case's own and those a remesh archived), rbcFoam's per-step
record and stop status, the remesh log and archives, and the dictionaries as editable files.

Dictionaries and fields are read and edited with foamlib's ``FoamFile``: an edit changes the
entry and leaves the rest of the file, comments included, as it was
(``benchmarks/case_dictionaries.py`` measured it against PyFoam's parser, which rewrites the
whole file; docs/decisions/case-on-disk.md). The one file it is slow on, the camera's profile
table of ``(x r)`` rows, make-case writes and nothing parses.
"""

from __future__ import annotations

import csv
import re
import shutil
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from ..errors import FoamrbcError
from .steps import read_last_step, read_step_dicts

POST = Path("postProcessing") / "rbcFoam"
STEPS_CSV = POST / "steps.csv"
STATUS = POST / "status"
REMESH_LOG = POST / "remeshes.csv"
REMESH_LOG_HEADER = "time_s,cells_before,cells_after,seconds,archive,resampled,reason"
HISTORY = Path("history")
STATE = Path(".foamrbc")
FINISHED = STATE / "finished"
FAILED = STATE / "failed"
#: what make-case writes last: a case without it was cut short while being made
CASE_SUMMARY = Path("case-summary.json")
#: significant digits of the fields foamrbc writes into a case: the template's writePrecision,
#: so that a field foamrbc wrote reads back as one rbcFoam would have written
FIELD_DIGITS = 15


@dataclass(frozen=True)
class SolverStatus:
    """rbcFoam's stop status: ``state`` finished | remesh | diverged, the time and the reason."""

    state: str
    time_s: float
    reason: str


@dataclass(frozen=True)
class RemeshRecord:
    """One line of ``remeshes.csv``: when and why the fluid was remeshed, and where the old mesh went."""

    time_s: float
    cells_before: int
    cells_after: int
    seconds: float
    archive: str
    resampled: bool
    reason: str


def _is_time_name(name: str) -> bool:
    try:
        float(name)
    except ValueError:
        return False
    return True


def time_directories(folder: Path) -> list[tuple[float, Path]]:
    """(time [s], directory) of every numeric time directory of a folder, in time order."""
    found = [(float(p.name), p) for p in Path(folder).iterdir() if p.is_dir() and _is_time_name(p.name)]
    return sorted(found, key=lambda item: item[0])


def _rounded(values: np.ndarray, digits: int = FIELD_DIGITS) -> np.ndarray:
    """Values rounded to ``digits`` significant digits (what a field written at that precision holds)."""
    values = np.asarray(values, dtype=float)
    return np.vectorize(lambda v: float(f"{v:.{digits}g}"), otypes=[float])(values) if values.size else values


class RbcCase:
    """A foamrbc case directory: made by ``foamrbc make-case``, run by ``foamrbc run``."""

    def __init__(self, path: Path | str):
        self.path = Path(path)

    def __repr__(self) -> str:
        return f"RbcCase({str(self.path)!r})"

    # -- what was asked -----------------------------------------------------------------

    @property
    def scene_file(self) -> Path:
        return self.path / "scene.yaml"

    def is_case(self) -> bool:
        return self.scene_file.is_file()

    def require(self) -> "RbcCase":
        """This case, or a clear error if the folder is not one."""
        if not self.is_case():
            raise FoamrbcError(f"{self.path} is not a foamrbc case (no scene.yaml); make one with `foamrbc make-case`")
        return self

    @cached_property
    def scene(self) -> dict:
        from ..scene import load_scene

        return load_scene(self.require().scene_file)

    # -- the mesh's size, from the header OpenFOAM writes in constant/polyMesh/owner -----------

    def mesh_size(self) -> tuple[int, int] | None:
        """(cells, points) of ``constant/polyMesh``, or None without a mesh."""
        owner = self.path / "constant" / "polyMesh" / "owner"
        if not owner.is_file():
            return None
        with open(owner, errors="replace") as f:
            head = f.read(4096)
        cells, points = re.search(r"nCells:\s*(\d+)", head), re.search(r"nPoints:\s*(\d+)", head)
        return (int(cells.group(1)), int(points.group(1))) if cells and points else None

    # -- written times ------------------------------------------------------------------

    def times(self) -> list[tuple[float, Path]]:
        """(time [s], directory) of the case's own time directories, 0 included, in time order."""
        return time_directories(self.path)

    def latest_time(self) -> Path | None:
        times = self.times()
        return times[-1][1] if times else None

    def remesh_archives(self) -> list[Path]:
        """``history/remesh-N``, in the order the remeshes happened (each a case of its own)."""
        history = self.path / HISTORY
        if not history.is_dir():
            return []
        found = [a for a in history.glob("remesh-*") if a.name[len("remesh-"):].isdigit()]
        return sorted(found, key=lambda a: int(a.name[len("remesh-"):]))

    def next_remesh_archive(self) -> Path:
        archives = self.remesh_archives()
        n = int(archives[-1].name[len("remesh-"):]) if archives else 0
        return self.path / HISTORY / f"remesh-{n + 1}"

    def locate_time(self, name: str) -> tuple[Path, Path] | None:
        """(the case it belongs to, the directory) of the written time ``name``: the case's own,
        else the remesh archive that kept it (a remesh moves the times before it there). None if
        neither has it."""
        if (self.path / name).is_dir():
            return self.path, self.path / name
        # the latest first: a remesh time is in two archives, and the later one holds its remapped copy
        for archive in reversed(self.remesh_archives()):
            if (archive / name).is_dir():
                return archive, archive / name
        return None

    def all_times(self) -> list[tuple[float, Path, Path]]:
        """(time, case it belongs to, directory) of every written time after 0, the remesh
        archives' included (a time in two places: the later holder's copy), in time order."""
        found: dict[float, tuple[Path, Path]] = {}
        for holder in [*self.remesh_archives(), self.path]:
            for t, d in time_directories(holder):
                if t > 0:
                    found[t] = (holder, d)
        return [(t, *found[t]) for t in sorted(found)]

    def set_aside(self, time_dir: Path, why: str = "incomplete") -> Path:
        """Move a written time out of the way to ``history/WHY-T`` (nothing is deleted)."""
        target = self.path / HISTORY / f"{why}-{time_dir.name}"
        target.parent.mkdir(exist_ok=True)
        shutil.move(str(time_dir), target)
        return target

    # -- rbcFoam's records ------------------------------------------------------------------

    @property
    def steps_csv(self) -> Path:
        return self.path / STEPS_CSV

    def steps(self) -> list[dict[str, float]]:
        """The completed rows of ``steps.csv`` as ``{column: value}`` (a line being written is left out)."""
        return read_step_dicts(self.steps_csv)

    def last_step(self) -> dict[str, float] | None:
        return read_last_step(self.steps_csv)

    def step_count(self) -> int:
        return len(self.steps())

    def status(self) -> SolverStatus | None:
        """rbcFoam's ``status`` file (written when it stops), or None before it has stopped."""
        path = self.path / STATUS
        if not path.is_file():
            return None
        from foamlib import FoamFile

        try:
            entries = dict(FoamFile(path))
        except Exception:  # a file cut by a kill: as if rbcFoam had not stopped yet
            return None
        if "state" not in entries:
            return None
        return SolverStatus(str(entries["state"]), float(entries.get("time", float("nan"))),
                            str(entries.get("reason", "")).strip('"'))

    def clear_status(self) -> None:
        (self.path / STATUS).unlink(missing_ok=True)

    def remeshes(self) -> list[RemeshRecord]:
        """Every remesh of the run, from ``remeshes.csv`` (one line per remesh, in order)."""
        log = self.path / REMESH_LOG
        if not log.is_file():
            return []
        with open(log, newline="") as f:
            return [RemeshRecord(float(r["time_s"]), int(r["cells_before"]), int(r["cells_after"]),
                                 float(r["seconds"]), r["archive"], r["resampled"] == "1", r["reason"])
                    for r in csv.DictReader(f)]

    def remesh_count(self) -> int:
        return len(self.remeshes())

    def record_remesh(self, record: RemeshRecord) -> None:
        log = self.path / REMESH_LOG
        log.parent.mkdir(parents=True, exist_ok=True)
        if not log.exists():
            log.write_text(REMESH_LOG_HEADER + "\n")
        with open(log, "a") as f:
            f.write(f"{record.time_s:.12g},{record.cells_before},{record.cells_after},{record.seconds},"
                    f"{record.archive},{int(record.resampled)},\"{record.reason}\"\n")

    def surface_field_value(self, function: str) -> list[tuple[float, float]]:
        """(time, value) rows of a surfaceFieldValue function object's record, across restarts."""
        rows: dict[float, float] = {}
        records = (self.path / "postProcessing" / function).glob("*/surfaceFieldValue.dat")
        for dat in sorted(records, key=lambda p: float(p.parent.name)):
            for line in dat.read_text().splitlines():
                if line.startswith("#") or not line.strip():
                    continue
                t, v = line.split()[:2]
                rows[float(t)] = float(v)
        return sorted(rows.items())

    def logs(self, program: str = "rbcFoam") -> list[Path]:
        """The program's logs, oldest first (``log.rbcFoam``, ``log.rbcFoam.1``, ...)."""
        return sorted(self.path.glob(f"log.{program}*"), key=lambda p: p.stat().st_mtime)

    def next_log_name(self, program: str = "rbcFoam") -> str:
        n = len(self.logs(program))
        return f"log.{program}" if n == 0 else f"log.{program}.{n}"

    # -- the run's own state ----------------------------------------------------------------

    def finished(self) -> str | None:
        """What the finished marker says (the run is complete), or None."""
        marker = self.path / FINISHED
        return marker.read_text().strip() if marker.is_file() else None

    def mark_finished(self, text: str) -> None:
        (self.path / STATE).mkdir(exist_ok=True)
        (self.path / FINISHED).write_text(text.rstrip("\n") + "\n")

    def clear_finished(self) -> None:
        (self.path / FINISHED).unlink(missing_ok=True)

    def set_end_time(self, end_s: float) -> None:
        """Move the run's end time: the scene file's ``time.end_s`` and controlDict's ``endTime``."""
        from ..scene import dump_scene, load_scene

        scene = load_scene(self.require().scene_file)
        scene["time"]["end_s"] = float(end_s)
        self.scene_file.write_text(dump_scene(scene))
        self.control_dict["endTime"] = float(end_s)
        self.__dict__.pop("scene", None)  # the cached scene is the old one

    def is_made(self) -> bool:
        """make-case completed (it writes ``case-summary.json`` last)."""
        return self.is_case() and (self.path / CASE_SUMMARY).is_file()

    def failure(self) -> str | None:
        """Why the last run of the case failed, as recorded by :meth:`mark_failed` (``foamrbc sweep``), or None."""
        marker = self.path / FAILED
        return marker.read_text().strip() if marker.is_file() else None

    def mark_failed(self, reason: str) -> None:
        """Record why a run failed (written to a temporary file and renamed: never half a reason)."""
        (self.path / STATE).mkdir(parents=True, exist_ok=True)
        tmp = self.path / (str(FAILED) + ".writing")
        tmp.write_text(reason.rstrip("\n") + "\n")
        tmp.replace(self.path / FAILED)

    def clear_failure(self) -> None:
        (self.path / FAILED).unlink(missing_ok=True)

    def discard_results(self) -> None:
        """Back to the state make-case left: every time after 0 and every result removed."""
        for t, d in self.times():
            if t != 0:
                shutil.rmtree(d)
        for name in ("postProcessing", STATE, "results.h5", "report"):
            path = self.path / name
            if path.is_dir():
                shutil.rmtree(path)
            elif path.exists():
                path.unlink()

    # -- dictionaries -------------------------------------------------------------------

    def dictionary(self, relative: str | Path):
        """An OpenFOAM dictionary or field of the case as an editable foamlib ``FoamFile``."""
        from foamlib import FoamFile

        path = self.path / relative
        if not path.is_file():
            raise FoamrbcError(f"{path} does not exist; is {self.path} a complete case?")
        return FoamFile(path)

    @property
    def control_dict(self):
        return self.dictionary("system/controlDict")

    @property
    def fv_solution(self):
        return self.dictionary("system/fvSolution")

    def set_rbc_controls(self, entries: dict[str, object] | None = None, relax_u: float | None = None) -> None:
        """Set entries of fvSolution's ``RBC { }`` and, if given, the U equation's relaxation."""
        fv = self.fv_solution
        if "RBC" not in fv:
            raise FoamrbcError(f"{fv.path}: no RBC dictionary; is this an rbcFoam case?")
        for key, value in (entries or {}).items():
            fv["RBC", key] = value
        if relax_u is not None:
            if ("relaxationFactors", "equations", "U") not in fv:
                raise FoamrbcError(f"{fv.path}: no 'relaxationFactors {{ equations {{ U ...; }} }}' entry")
            fv["relaxationFactors", "equations", "U"] = relax_u

    def set_internal_field(self, field_file: Path, values: np.ndarray) -> None:
        """Replace a field file's internalField by ``values`` (one per cell), boundaries kept,
        written at the fields' precision (:data:`FIELD_DIGITS`)."""
        from foamlib import FoamFile

        FoamFile(field_file)["internalField"] = _rounded(values)

    def add_to_species_balance(self, time_dir: Path, change_mol: float) -> None:
        """Add O2 brought into the window from outside the transport (a remesh's refit) to the
        run's starting content in ``TIME/uniform/speciesBalance``, so that rbcFoam's balance
        (content - start - wall inflow + outflow) stays a residual of the transport."""
        from foamlib import FoamFile

        path = time_dir / "uniform" / "speciesBalance"
        if not path.is_file():
            return
        balance = FoamFile(path)
        if "initialContent" not in balance:
            raise FoamrbcError(f"{path}: no initialContent entry; the O2 balance cannot be carried over the remesh")
        balance["initialContent"] = float(balance["initialContent"]) + change_mol

    def time_precision(self) -> int | None:
        control = self.path / "system" / "controlDict"
        return int(self.control_dict["timePrecision"]) if control.is_file() else None

    def set_time_precision(self, digits: int) -> None:
        self.control_dict["timePrecision"] = int(digits)
