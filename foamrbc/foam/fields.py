"""Reading OpenFOAM ASCII field files into numpy (internal field values only)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

_WIDTH = {"Scalar": 1, "Vector": 3, "SymmTensor": 6, "Tensor": 9}


def read_internal_field(path: Path | str, n_cells: int | None = None) -> np.ndarray:
    """Values of ``internalField`` as an (N,) or (N, k) array; a uniform field needs ``n_cells``.

    Read with foamlib (the case's dictionaries are, see foamrbc.case.rbc_case); a file that does
    not parse (being written, or cut by a kill) raises ValueError."""
    from foamlib import FoamFile

    try:
        field = FoamFile(path)
        value = np.asarray(field["internalField"], dtype=float)
        kind = str(field.class_ or "")
    except (KeyError, OSError):
        raise
    except Exception as exc:  # foamlib's parse errors: an incomplete or foreign file
        raise ValueError(f"{path}: no readable internalField ({exc})") from exc
    width = next((w for name, w in _WIDTH.items() if kind.endswith(f"{name}Field")), None)
    uniform = value.ndim == 0 or (value.ndim == 1 and width not in (None, 1) and value.size == width)
    if not uniform:
        return value
    if n_cells is None:
        raise ValueError(f"{path}: uniform internalField; pass n_cells")
    return np.tile(value, (n_cells, 1)) if value.size > 1 else np.full(n_cells, float(value))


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
