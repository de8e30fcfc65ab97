"""Running rbcFoam on a case: progress, results as the run goes, and why it stopped.

rbcFoam writes one CSV line per step (``postProcessing/rbcFoam/steps.csv``) and,
when it stops, ``postProcessing/rbcFoam/status`` (``state finished|remesh|
diverged; time T; reason "..."``). This module runs it with the progress of the
simulated time, the cells' position and an ETA, keeps ``results.h5`` in step
with the CSV while it runs (a killed run loses at most the step in progress),
and turns the end state into a clear outcome.
"""

from __future__ import annotations

import re
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from tqdm import tqdm

from ..errors import FoamrbcError, OpenFOAMError

STEPS_CSV = Path("postProcessing") / "rbcFoam" / "steps.csv"
STATUS = Path("postProcessing") / "rbcFoam" / "status"
_STATUS_ENTRY = re.compile(r'^\s*(\w+)\s+("(?:[^"]*)"|[^;]*);', re.M)
_TIME_LINE = re.compile(r"^Time = ([0-9.eE+-]+)")


@dataclass(frozen=True)
class SolverOutcome:
    state: str  # finished | remesh | diverged | killed | crashed; stopped: a remesh asked for with quality.remesh off
    time_s: float
    reason: str


# OpenFOAM's signal handlers print their name in the stack trace of a crash
_CRASHES = {"Foam::sigFpe::sigHandler": "a floating-point exception (FOAM_SIGFPE: a NaN or a division by zero)",
            "Foam::sigSegv::sigHandler": "a segmentation fault"}


def outcome_without_status(log_text: str, log: str) -> SolverOutcome:
    """What to say of an rbcFoam that wrote no status: a crash its log names, or a kill."""
    for handler, what in _CRASHES.items():
        if handler in log_text:
            return SolverOutcome("crashed", float("nan"), f"rbcFoam crashed on {what}; the stack trace is in {log}")
    return SolverOutcome("killed", float("nan"), "rbcFoam ended without a status (killed?)")


def read_status(case: Path) -> SolverOutcome | None:
    path = case / STATUS
    if not path.is_file():
        return None
    entries = {k: v.strip('"') for k, v in _STATUS_ENTRY.findall(path.read_text())}
    return SolverOutcome(entries.get("state", "unknown"), float(entries.get("time", "nan")),
                         entries.get("reason", ""))


def last_step(case: Path) -> dict[str, float] | None:
    """The last complete line of steps.csv as a dict (None before the first step)."""
    path = case / STEPS_CSV
    if not path.is_file():
        return None
    lines = path.read_text().splitlines()
    if len(lines) < 2:
        return None
    header = lines[0].split(",")
    values = lines[-1].split(",")
    if len(values) != len(header):  # a line being written
        if len(lines) < 3:
            return None
        values = lines[-2].split(",")
    return dict(zip(header, map(float, values)))


def _sync_results(case: Path) -> None:
    from ..post.results import sync_from_steps_csv

    sync_from_steps_csv(case)


_TIME_PRECISION = re.compile(r"^(timePrecision\s+)(\d+)(\s*;)", re.M)


def match_time_precision(case: Path) -> int | None:
    """Raise controlDict's ``timePrecision`` to the digits of the latest time directory's name.

    rbcFoam's adjustable steps give times such as 1.1446953418672 that need more digits than the
    template's 12; OpenFOAM raises its precision on a restart to find such a directory, but on
    one of capillary-1's restarts (OpenFOAM v1912) it did not, and the run stopped on "cannot
    find file .../1.14469534187/p". Returns the precision set, or None if none was needed."""
    from ..post.case_mesh import time_dirs

    control = case / "system" / "controlDict"
    times = time_dirs(case)
    if not times or not control.is_file():
        return None
    latest = times[-1][1].name
    needed = next(p for p in range(1, 18) if f"{float(latest):.{p}g}" == latest or p == 17)
    text = control.read_text()
    m = _TIME_PRECISION.search(text)
    if m is None or int(m.group(2)) >= needed:
        return None
    control.write_text(text[:m.start()] + f"{m.group(1)}{needed}{m.group(3)}" + text[m.end():])
    return needed


def run_rbcfoam(case: Path, scene: dict, sync_interval_s: float = 2.0) -> SolverOutcome:
    """Run rbcFoam to its end time (or until it stops), keeping results.h5 current."""
    from ..foam import build, run_program
    from ..foam.build import built_env

    build(progress=lambda msg: print(f"[build] {msg}"))
    (case / STATUS).unlink(missing_ok=True)
    end_time = scene["time"]["end_s"]
    n_cells = scene["cells"]["count"]

    resumed = last_step(case)  # a resumed or remeshed run starts where the last one stopped
    match_time_precision(case)
    bar = tqdm(total=end_time, initial=resumed["time_s"] if resumed else 0.0, desc="rbcFoam", unit=" s(sim)", file=sys.stderr, dynamic_ncols=True,
               mininterval=1.0 if sys.stderr.isatty() else 30.0,
               bar_format="{l_bar}{bar}| t = {n:.4g}/{total:.4g} s [{elapsed}<{remaining}] {postfix}")
    stop_sync = threading.Event()

    def keep_results_current() -> None:
        while not stop_sync.wait(sync_interval_s):
            try:
                _sync_results(case)
            except Exception as exc:  # never let reporting kill the run; say it once at the end
                print(f"foamrbc: results.h5 not updated: {exc}", file=sys.stderr)
                return

    def on_line(line: str) -> None:
        m = _TIME_LINE.match(line)
        if m:
            bar.update(max(0.0, float(m.group(1)) - bar.n))
            step = last_step(case)
            if step and n_cells:
                xs = [step[f"centroid_x_m_{k}"] for k in range(n_cells)]
                solved = ("flow frozen" if step.get("flow_frozen", 0) == 1
                          else f"{int(step['outer_iterations'])} outer")
                bar.set_postfix_str(f"cells at {1e6 * sum(xs) / len(xs):.1f} um, "
                                    f"dt {step['dt_s']:.2g} s, {solved}", refresh=False)

    syncer = threading.Thread(target=keep_results_current, daemon=True)
    syncer.start()
    started = time.time()
    try:
        run_program("rbcFoam", case, env=built_env(), log_name=_next_log(case), on_line=on_line, check=False)
    finally:
        stop_sync.set()
        syncer.join()
        bar.close()
        _sync_results(case)
    outcome = read_status(case)
    if outcome is None:
        log_text = (case / _current_log(case)).read_text(errors="replace")
        from ..foam import foam_fatal_message

        message = foam_fatal_message(log_text)
        if message:
            raise OpenFOAMError("rbcFoam", message, str(case / _current_log(case)))
        outcome = outcome_without_status(log_text, str(case / _current_log(case)))
    print(f"{case}: rbcFoam {outcome.state} at t = {outcome.time_s:.6g} s after "
          f"{time.time() - started:.0f} s: {outcome.reason}")
    return outcome


def _logs(case: Path) -> list[Path]:
    return sorted(case.glob("log.rbcFoam*"), key=lambda p: p.stat().st_mtime)


def _next_log(case: Path) -> str:
    n = len(_logs(case))
    return "log.rbcFoam" if n == 0 else f"log.rbcFoam.{n}"


def _current_log(case: Path) -> str:
    logs = _logs(case)
    if not logs:
        raise FoamrbcError(f"no rbcFoam log in {case}")
    return logs[-1].name
