"""Edit a rendered case's solver controls (system/fvSolution) for verification runs."""

from __future__ import annotations

import re
from pathlib import Path


def set_rbc_controls(case: Path, entries: dict[str, object] | None = None,
                     relax_u: float | None = None) -> None:
    """Set entries of ``RBC { }`` (replacing an existing key, else appending) and the U relaxation.

    Values are written as OpenFOAM tokens: ``True``/``False`` become ``yes``/``no``.
    """
    path = Path(case) / "system" / "fvSolution"
    text = path.read_text()
    start = re.search(r"\nRBC\s*\{", text)
    if start is None:
        raise ValueError(f"{path}: no RBC dictionary")
    end = text.index("\n}", start.end())
    block = text[start.start():end]
    for key, value in (entries or {}).items():
        token = {True: "yes", False: "no"}.get(value, value) if isinstance(value, bool) else value
        pattern = rf"(\n\s*){re.escape(key)}\s+[^;]*;"
        if re.search(pattern, block):
            block = re.sub(pattern, lambda m: f"{m.group(1)}{key} {token};", block)
        else:
            block += f"\n    {key} {token};"
    text = text[:start.start()] + block + text[end:]
    if relax_u is not None:
        text, n = re.subn(r"(equations\s*\{\s*U\s+)[^;]+;", rf"\g<1>{relax_u};", text)
        if n != 1:
            raise ValueError(f"{path}: no 'equations {{ U ...; }}' relaxation entry")
    path.write_text(text)
