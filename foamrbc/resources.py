"""The data foamrbc ships: its built-in scenes and its case templates.

Both sit at the repository's top level (``cases/``, ``templates/``), where the product's layout
puts them, and are installed as the packages ``foamrbc.scenes`` and ``foamrbc.templates``
(``setup.py`` maps the folders), so an installed wheel makes cases as a checkout does. A source
tree (``setup.py`` beside the package) reads its own folders, installed or not, even where another
checkout is installed in editable mode.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

_CHECKOUT = Path(__file__).resolve().parent.parent


def _package_dir(package: str, checkout_folder: str) -> Path:
    if (_CHECKOUT / "setup.py").is_file() and (_CHECKOUT / checkout_folder).is_dir():
        return _CHECKOUT / checkout_folder
    return Path(str(resources.files(package)))


def scenes_dir() -> Path:
    """The built-in scenes, one YAML file each (``foamrbc scenes`` lists them)."""
    return _package_dir("foamrbc.scenes", "cases")


def templates_dir() -> Path:
    """The OpenFOAM dictionaries with ``{{placeholders}}`` that make-case renders."""
    return _package_dir("foamrbc.templates", "templates")
