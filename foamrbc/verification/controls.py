"""Edit a rendered case's solver controls (system/fvSolution) for verification runs."""

from __future__ import annotations

from pathlib import Path

from ..case.rbc_case import RbcCase


def set_rbc_controls(case: Path, entries: dict[str, object] | None = None,
                     relax_u: float | None = None) -> None:
    """Set entries of ``RBC { }`` (replacing an existing key, else adding it) and the U relaxation.

    Python booleans are written as OpenFOAM's ``yes``/``no``."""
    RbcCase(case).set_rbc_controls(entries, relax_u)
