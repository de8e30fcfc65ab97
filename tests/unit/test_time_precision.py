"""foamrbc run raises controlDict's timePrecision to the digits of the time it resumes from."""

from __future__ import annotations

from foamrbc.run.solver import match_time_precision

CONTROL = "application rbcFoam;\ntimeFormat general;\ntimePrecision   12;\nwriteFormat ascii;\n"


def _case(tmp_path, *times):
    (tmp_path / "system").mkdir()
    (tmp_path / "system" / "controlDict").write_text(CONTROL)
    for t in ("0",) + times:
        (tmp_path / t).mkdir()
    return tmp_path


def test_a_time_with_more_digits_than_the_precision_raises_it(tmp_path):
    # capillary-1's restart that stopped on "cannot find file .../1.14469534187/p"
    case = _case(tmp_path, "1.1426953418672", "1.1446953418672")
    assert match_time_precision(case) == 14
    text = (case / "system" / "controlDict").read_text()
    # the entry changed, the rest of the file as it was
    assert "timePrecision 14;" in text
    others = [line for line in text.splitlines() if line.strip() and "timePrecision" not in line]
    assert others == [line for line in CONTROL.splitlines() if "timePrecision" not in line]
    # and the latest time, formatted as OpenFOAM does (%g at that precision), is the directory
    assert f"{1.1446953418672:.14g}" == "1.1446953418672"


def test_short_times_leave_the_precision_alone(tmp_path):
    case = _case(tmp_path, "0.05", "1.06576923529")
    assert match_time_precision(case) is None
    assert (case / "system" / "controlDict").read_text() == CONTROL
