"""Reading OpenFOAM ASCII field files into numpy (internal field values only)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

_UNIFORM = re.compile(r"internalField\s+uniform\s+(\([^)]*\)|[^;]+);")
_NONUNIFORM = re.compile(r"internalField\s+nonuniform\s+List<(\w+)>\s*(\d+)\s*\(")


def read_internal_field(path: Path | str, n_cells: int | None = None) -> np.ndarray:
    """Values of ``internalField`` as an (N,) or (N, k) array; a uniform field needs ``n_cells``."""
    text = Path(path).read_text()
    m = _NONUNIFORM.search(text)
    if m:
        kind, n = m.group(1), int(m.group(2))
        start = m.end()
        end = text.index("\n)", start)
        body = text[start:end].replace("(", " ").replace(")", " ")
        values = np.array(body.split(), dtype=float)
        width = {"scalar": 1, "vector": 3, "symmTensor": 6, "tensor": 9}[kind]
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
