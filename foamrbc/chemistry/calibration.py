"""Calibrate the common on-rate factor F so that P50 hits the target.

The seed multiplied every bimolecular rate constant by one factor to move
the model from the temperature of the measurements to 37 °C.  Here F scales
k_on_R and k_on_T with the off-rates held at their literature values (see
`mechanism` for why that is the reading that can move P50), so K_R, K_T ∝
1/F and P50 ∝ 1/F.  We nevertheless find F by root finding on the analytic
P50 rather than with the closed form P50(1)/target: the search does not rely
on that proportionality, and the closed form is checked in the tests.

Run ``python -m foamrbc.chemistry.calibration`` to print the calibration,
``--write`` to store F in hemoglobin.yaml (the only line it changes).
"""

from __future__ import annotations

import argparse
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from .mechanism import DEFAULT_MECHANISM_PATH, Mechanism, load_mechanism
from .mwc_equilibrium import hill_coefficient, p50_mmHg


@dataclass(frozen=True)
class Calibration:
    on_rate_factor: float
    p50_uncalibrated_mmHg: float
    p50_calibrated_mmHg: float
    p50_target_mmHg: float
    hill_n_at_p50: float
    K_R_calibrated_molm3: float
    K_T_calibrated_molm3: float

    def summary(self) -> str:
        return (
            f"on-rate factor F = {self.on_rate_factor:.10f}\n"
            f"P50 before = {self.p50_uncalibrated_mmHg:.4f} mmHg, after = {self.p50_calibrated_mmHg:.4f} mmHg "
            f"(target {self.p50_target_mmHg:g})\n"
            f"Hill n at P50 = {self.hill_n_at_p50:.4f}\n"
            f"K_R = {self.K_R_calibrated_molm3 * 1e3:.5f} uM, K_T = {self.K_T_calibrated_molm3 * 1e3:.3f} uM"
        )


def calibrate(mech: Mechanism, target_p50_mmHg: float | None = None) -> Calibration:
    target = mech.p50_target_mmHg if target_p50_mmHg is None else float(target_p50_mmHg)
    uncalibrated = mech.with_on_rate_factor(1.0)
    mismatch = lambda log_f: np.log(p50_mmHg(uncalibrated.with_on_rate_factor(np.exp(log_f))) / target)
    factor = float(np.exp(brentq(mismatch, np.log(1e-3), np.log(1e3), xtol=1e-15, rtol=1e-15)))
    calibrated = mech.with_on_rate_factor(factor)
    p50 = p50_mmHg(calibrated)
    return Calibration(
        on_rate_factor=factor,
        p50_uncalibrated_mmHg=p50_mmHg(uncalibrated),
        p50_calibrated_mmHg=p50,
        p50_target_mmHg=target,
        hill_n_at_p50=float(hill_coefficient(calibrated, p50)),
        K_R_calibrated_molm3=calibrated.K_R_molm3,
        K_T_calibrated_molm3=calibrated.K_T_molm3,
    )


_FACTOR_LINE = re.compile(r"^(\s*on_rate_factor:\s*)([^\s#]+)(.*)$", re.MULTILINE)


def write_on_rate_factor(path: Path, factor: float) -> None:
    """Replace the stored factor in place, keeping the file's comments."""
    text = Path(path).read_text(encoding="utf-8")
    new, count = _FACTOR_LINE.subn(lambda m: f"{m.group(1)}{factor!r}{m.group(3)}", text)
    if count != 1:
        raise ValueError(f"{path}: expected exactly one 'on_rate_factor:' line, found {count}")
    Path(path).write_text(new, encoding="utf-8")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mechanism", nargs="?", default=str(DEFAULT_MECHANISM_PATH))
    parser.add_argument("--write", action="store_true", help="store the factor in the mechanism file")
    args = parser.parse_args(argv)
    mech = load_mechanism(args.mechanism)
    cal = calibrate(mech)
    print(cal.summary())
    print(f"stored factor = {mech.on_rate_factor!r}")
    if args.write:
        write_on_rate_factor(Path(args.mechanism), cal.on_rate_factor)
        print(f"wrote on_rate_factor = {cal.on_rate_factor!r} to {args.mechanism}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
