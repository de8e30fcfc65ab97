"""What foamrbc run says of an rbcFoam that ended without writing its status."""

from __future__ import annotations

from foamrbc.run.solver import outcome_without_status

# the end of the four-mode capillary-1 run's log.rbcFoam.9 (OpenFOAM v1912, FOAM_SIGFPE on)
CRASH = """Time = 1.10942093914  deltaT = 2.20941742081448e-07
#0  Foam::error::printStack(Foam::Ostream&) at ??:?
#1  Foam::sigFpe::sigHandler(int) at ??:?
#2  ? in /lib/x86_64-linux-gnu/libc.so.6
"""


def test_a_floating_point_crash_is_named_with_its_log():
    outcome = outcome_without_status(CRASH, "case/log.rbcFoam.9")
    assert outcome.state == "crashed"
    assert "floating-point exception" in outcome.reason and "case/log.rbcFoam.9" in outcome.reason


def test_a_log_that_just_stops_is_a_kill():
    outcome = outcome_without_status("Time = 0.0002  deltaT = 0.0001\n", "case/log.rbcFoam")
    assert outcome.state == "killed" and "killed?" in outcome.reason
