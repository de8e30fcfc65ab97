"""Where foamrbc keeps what it downloads and builds (outside the checkout)."""

from __future__ import annotations

import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent.parent
#: C++ sources compiled with wmake
CXX_SOURCE_DIR = PACKAGE_DIR / "openfoam"


def cache_dir() -> Path:
    """``$FOAMRBC_CACHE``, else ``$XDG_CACHE_HOME/foamrbc``, else ``~/.cache/foamrbc``."""
    if os.environ.get("FOAMRBC_CACHE"):
        return Path(os.environ["FOAMRBC_CACHE"]).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "foamrbc"
