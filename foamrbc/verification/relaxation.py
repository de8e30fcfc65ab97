"""A red cell stretched away from its resting shape, relaxing in quiescent plasma.

The membrane is meshed on the seed's biconcave shape stretched axially by s and shrunk radially by
1/√s (a volume-preserving map of the meridian plane), and its reference positions are the unstretched
ones: the cell starts stressed and, in a closed tube, must return to the resting shape (L/D of the
reference membrane) with its volume unchanged.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from foamrbc.case import make_case
from foamrbc.geometry import ConstantProfile
from foamrbc.geometry.cells import rbc_shape
from foamrbc.mesh.measure import read_polymesh, zone_points
from foamrbc.mesh.meridian import MembraneContours, membrane_contours, mesh_meridian
from foamrbc.mesh.polymesh import write_wedge_polymesh
from foamrbc.scene import resolve
from foamrbc.verification.controls import set_rbc_controls
from foamrbc.foam.fields import write_vector_list
from foamrbc.case.rbc_case import RbcCase

UM = 1e-6


@dataclass(frozen=True)
class StretchedCell:
    case: Path
    stretch: float
    reference_aspect_ratio: float   # L/D of the reference (resting) membrane
    initial_aspect_ratio: float


def write_stretched_cell(case: Path, *, stretch: float = 1.2, tube_radius: float = 6 * UM,
                         size: float = 0.4 * UM, membrane_layers: int = 3,
                         cells_along: int | None = None, dt: float = 2e-5, end: float = 4e-3,
                         conserve_volume: bool = False) -> StretchedCell:
    """Write the case into ``case`` (must not exist). The volume is not restored by default
    (``conserveVolume no``), so the recorded volume is what the discretisation conserves."""
    case = Path(case)
    scene = resolve({"scene": "stretched-cell-relaxation", "physics": {"frame": "ale"},
                     "capillary": {"radius_um": tube_radius / UM, "start_um": -30, "end_um": 30},
                     "cells": {"count": 1, "mean_position_um": 0},
                     "mesh": {"size_um": size / UM, "membrane_layers": membrane_layers,
                              "upstream_margin_um": 8, "downstream_margin_um": 8},
                     "time": {"end_s": end, "dt_s": dt, "max_dt_s": 10 * dt, "adaptive": True,
                              "write_interval_s": end / 4}})
    make_case(scene, case, progress=lambda *_: None)

    shape = rbc_shape(scene["cells"]["shape"], None if scene["cells"].get("radius_um") is None
                      else scene["cells"]["radius_um"] * UM)
    rest = membrane_contours(shape, 0.0, _segments(shape, size, membrane_layers, cells_along))
    scale = np.array([stretch, 1 / np.sqrt(stretch)])
    stretched = MembraneContours(rest.outer * scale, rest.inner * scale, "stretched")
    x_min, x_max = -shape.diameter * stretch / 2 - 8 * UM, shape.diameter * stretch / 2 + 8 * UM
    mesh = mesh_meridian(ConstantProfile(tube_radius), [stretched], x_min, x_max, size=size,
                         membrane_layers=membrane_layers)
    shutil.rmtree(case / "constant" / "polyMesh")
    write_wedge_polymesh(mesh, case / "constant" / "polyMesh")
    RbcCase(case).dictionary("0/U")["boundaryField", "outlet"] = {"type": "noSlip"}

    poly = read_polymesh(case / "constant" / "polyMesh")
    points = zone_points(poly, "membrane_0")
    reference = poly.points.copy()
    # the inverse map: x / s axially, r sqrt(s) radially (y and z scale together on the wedge)
    reference[points] *= np.array([1 / stretch, np.sqrt(stretch), np.sqrt(stretch)])
    write_vector_list(case / "constant" / "pointReference", "pointReference", reference)
    set_rbc_controls(case, {"conserveVolume": conserve_volume})
    return StretchedCell(case, stretch, _aspect_ratio(rest.outer), _aspect_ratio(stretched.outer))


def _aspect_ratio(outer: np.ndarray) -> float:
    return float(np.ptp(outer[:, 0]) / (2 * outer[:, 1].max()))


def _segments(shape, size, layers, cells_along):
    if cells_along is not None:
        return int(cells_along)
    from foamrbc.mesh.meridian import MEMBRANE_ASPECT
    probe = membrane_contours(shape, 0.0, 400)
    segments = max(8, int(np.ceil(probe.outer_length / min(size, MEMBRANE_ASPECT * shape.membrane_thickness / layers))))
    return segments + segments % 2
