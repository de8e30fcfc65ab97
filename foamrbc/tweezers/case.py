"""`foamrbc make-case` for a tweezers scene: the 3D cell as an OpenFOAM polyMesh, checked by checkMesh.

The quasi-static solver works on the membrane's hexahedra directly; the polyMesh (cell zones
``membrane_0`` and ``cytosol_0``, patches ``outer``, ``bead_pulled``, ``bead_held``) is the same cell
for OpenFOAM's tools and for a 3D rbcFoam.
"""

from __future__ import annotations

import re
from pathlib import Path

from ..errors import FoamrbcError
from ..foam.runner import run_program
from ..geometry.cells import rbc_shape
from ..mesh.cell3d import cell_mesh_3d, write_gmsh
from .settings import validate_tweezers_settings

UM = 1e-6
_HEADER = "FoamFile {{ version 2.0; format ascii; class dictionary; object {}; }}\n"
_SYSTEM = {
    "controlDict": "application none; startFrom startTime; startTime 0; stopAt endTime; endTime 1; deltaT 1;\n"
                   "writeControl timeStep; writeInterval 1; writeFormat ascii; writePrecision 12;\n",
    "fvSchemes": "ddtSchemes { default steadyState; } gradSchemes { default Gauss linear; }\n"
                 "divSchemes { default none; } laplacianSchemes { default Gauss linear corrected; }\n"
                 "interpolationSchemes { default linear; } snGradSchemes { default corrected; }\n",
    "fvSolution": "",
}


def write_tweezers_mesh(scene: dict, case_dir: Path, progress=print) -> dict:
    settings = validate_tweezers_settings(scene.get("tweezers"))
    shape = rbc_shape(scene["cells"]["shape"], membrane_thickness=scene["membrane"]["thickness_um"] * UM)
    mesh = cell_mesh_3d(shape, settings["element_size_um"] * UM, layers=scene["mesh"]["membrane_layers"],
                        contact_diameter=settings["contact_diameter_um"] * UM)
    progress(f"3D {shape.name} cell: {mesh.summary()}; meshing the cytosol (gmsh) ...")
    system = Path(case_dir) / "system"
    system.mkdir(parents=True, exist_ok=True)
    for name, body in _SYSTEM.items():
        (system / name).write_text(_HEADER.format(name) + body)
    msh = Path(case_dir) / "constant" / "cell3d.msh"
    msh.parent.mkdir(exist_ok=True)
    write_gmsh(mesh, msh)
    run_program("gmshToFoam", case_dir, [str(msh)])
    run_program("checkMesh", case_dir, [], check=False)
    log = (Path(case_dir) / "log.checkMesh").read_text()
    if "Mesh OK." not in log:
        raise FoamrbcError(f"checkMesh does not pass the 3D cell's mesh: see {case_dir}/log.checkMesh")
    counts = {k: int(v) for k, v in re.findall(r"^\s+(hexahedra|pyramids|tetrahedra):\s+(\d+)", log, re.M)}
    return {"membrane_hexahedra": len(mesh.hexes), "cells": counts, "checkMesh": "Mesh OK"}
