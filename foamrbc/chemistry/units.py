"""Conversion of the units used in hemoglobin.yaml to SI.

The literature gives concentrations in µM, rate constants per molar and
pressures in mmHg; the code works in mol/m³, m³/(mol·s), 1/s and Pa.  Only
the units that the mechanism file actually uses are listed, so a typo in
the file fails loudly instead of being read as dimensionless.
"""

from __future__ import annotations

#: 1 mmHg in Pa (conventional millimetre of mercury, 13.5951 g/cm³ · g_n · 1 mm).
MMHG_PA = 133.322387415

#: unit as written in the mechanism file -> (factor to SI, SI unit label)
_TO_SI: dict[str, tuple[float, str]] = {
    "1": (1.0, "1"),
    "K": (1.0, "K"),
    "1/s": (1.0, "1/s"),
    "uM": (1e-3, "mol/m3"),
    "mM": (1.0, "mol/m3"),
    "M": (1e3, "mol/m3"),
    "mol/m3": (1.0, "mol/m3"),
    "1/(M s)": (1e-3, "m3/(mol s)"),
    "m3/(mol s)": (1.0, "m3/(mol s)"),
    "mmHg": (MMHG_PA, "Pa"),
    "Pa": (1.0, "Pa"),
    "mol/(m3 mmHg)": (1.0 / MMHG_PA, "mol/(m3 Pa)"),
    "mol/(m3 Pa)": (1.0, "mol/(m3 Pa)"),
}


def to_si(value: float, units: str) -> tuple[float, str]:
    """Return (value in SI, SI unit label); KeyError names the unknown unit."""
    try:
        factor, label = _TO_SI[units]
    except KeyError:
        raise KeyError(f"unknown unit {units!r}; known: {', '.join(_TO_SI)}") from None
    return float(value) * factor, label
