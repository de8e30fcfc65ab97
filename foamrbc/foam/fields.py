"""Reading OpenFOAM ASCII field files into numpy (internal field values only), and writing lists."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

_UNIFORM = re.compile(r"internalField\s+uniform\s+(\([^)]*\)|[^;]+);")
_NONUNIFORM = re.compile(r"internalField\s+nonuniform\s+List<(\w+)>\s*(\d+)\s*\(")
_WIDTH = {"scalar": 1, "vector": 3, "symmTensor": 6, "tensor": 9}
#: the end of a list of tuples: the last tuple's ")" and the list's
_TUPLES_END = re.compile(r"\)\s*\)")


def read_internal_field(path: Path | str, n_cells: int | None = None) -> np.ndarray:
    """Values of ``internalField`` as an (N,) or (N, k) array; a uniform field needs ``n_cells``.

    Reads OpenFOAM's ASCII lists whether written a value per line (OpenFOAM) or on one line
    (foamlib, which writes foamrbc's edits). A file cut short (being written, or killed while
    writing) raises ValueError at once: the values it holds are counted against the list's length
    (foamlib's general parser can take minutes to give up on such a file)."""
    text = Path(path).read_text()
    m = _NONUNIFORM.search(text)
    if m:
        kind, n = m.group(1), int(m.group(2))
        width = _WIDTH.get(kind)
        if width is None:
            raise ValueError(f"{path}: internalField of List<{kind}>, not a scalar, vector or tensor list")
        if width > 1:
            end = _TUPLES_END.search(text, m.end())
            stop = end.start() + 1 if end else -1
        else:
            stop = text.find(")", m.end())
        if stop < 0:
            raise ValueError(f"{path}: internalField list not closed (cut short?)")
        try:
            values = np.array(text[m.end():stop].replace("(", " ").replace(")", " ").split(), dtype=float)
        except ValueError as exc:
            raise ValueError(f"{path}: internalField list unreadable ({exc})") from None
        if values.size != n * width:
            raise ValueError(f"{path}: internalField says {n} values, holds {values.size // width} (cut short?)")
        return values.reshape(n, width) if width > 1 else values
    m = _UNIFORM.search(text)
    if not m:
        raise ValueError(f"{path}: no internalField found")
    if n_cells is None:
        raise ValueError(f"{path}: uniform internalField; pass n_cells")
    value = np.array(m.group(1).strip("()").split(), dtype=float)
    return np.tile(value, (n_cells, 1)) if value.size > 1 else np.full(n_cells, value[0])


def write_vector_list(path: Path | str, obj: str, values: np.ndarray) -> None:
    """Write an (N, 3) array as an OpenFOAM ``vectorField`` file (e.g. ``constant/pointReference``)."""
    body = "\n".join(f"({x:.15g} {y:.15g} {z:.15g})" for x, y, z in values)
    Path(path).write_text(f"FoamFile {{ version 2.0; format ascii; class vectorField; object {obj}; }}\n"
                          f"{len(values)}\n(\n{body}\n)\n")


def write_tensor_field(path: Path | str, values: np.ndarray) -> None:
    """Write an (N, 9) array as a dimensionless ``volTensorField`` (the membrane's F) on a wedge case."""
    body = "\n".join("(" + " ".join(f"{v:.15g}" for v in row) + ")" for row in values)
    Path(path).write_text(
        f"FoamFile {{ version 2.0; format ascii; class volTensorField; object {Path(path).name}; }}\n"
        "dimensions [0 0 0 0 0 0 0];\n"
        f"internalField nonuniform List<tensor> {len(values)}\n(\n{body}\n)\n;\n"
        'boundaryField { ".*" { type zeroGradient; } front { type wedge; } back { type wedge; } }\n')
