"""Balanced forces in rbcFoam: a pre-stressed spherical cell at rest in quiescent plasma.

The membrane's reference sphere is smaller by the stretch, so at the first step the membrane is
in equal-biaxial tension and the enclosed cytosol must carry a pressure jump; the exact answer is
zero velocity. Prints the pressure jump against the thick-shell value (radial equilibrium of the
incompressible Yeoh shell) and the largest spurious velocity against the membrane relaxation
speed T / mu. A diagnostic script, not a test: the rbcFoam issue's balanced-force test will
assert on these numbers once the discretisation passes it.

    .venv/bin/python benchmarks/rbcfoam_balanced_forces.py [--stretch 1.05] [--dt 1e-5]
"""

from __future__ import annotations

import argparse
import math
import re
import shutil
import tempfile
from pathlib import Path

import numpy as np

from foamrbc.case import make_case
from foamrbc.foam import build, run_program
from foamrbc.foam.build import built_env
from foamrbc.foam.fields import read_internal_field
from foamrbc.geometry import ConstantProfile
from foamrbc.geometry.cells import RBCShape
from foamrbc.mesh.measure import read_polymesh
from foamrbc.mesh.meridian import mesh_meridian
from foamrbc.mesh.polymesh import write_wedge_polymesh
from foamrbc.scene import resolve

UM = 1e-6


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stretch", type=float, default=1.05)
    ap.add_argument("--dt", type=float, default=1e-5)
    ap.add_argument("--radius-um", type=float, default=2.0)
    ap.add_argument("--size-um", type=float, default=0.3)
    ap.add_argument("--rbc", action="append", default=[], metavar="KEY=VALUE",
                    help="override an entry of system/fvSolution's RBC dictionary (repeatable)")
    ap.add_argument("--layers", type=int, default=3, help="cell layers across the membrane")
    ap.add_argument("--along", type=int, help="membrane cells along the meridian (default: from the size)")
    ap.add_argument("--point-prestress", action="store_true",
                    help="start from F fitted to the reference points (mesh-dependent, non-uniform tension) "
                         "instead of the exact equal-biaxial F at each cell centre")
    ap.add_argument("--relax-u", type=float, help="override the momentum relaxation factor")
    args = ap.parse_args()

    build(progress=lambda *_: None)
    work = Path(tempfile.mkdtemp(prefix="balanced-"))
    case = work / "case"
    scene = resolve({"scene": "balanced-forces",
                     "capillary": {"radius_um": 2 * args.radius_um, "start_um": -20, "end_um": 20},
                     "cells": {"count": 1, "radius_um": args.radius_um, "mean_position_um": 0},
                     "mesh": {"size_um": args.size_um, "upstream_margin_um": 5, "downstream_margin_um": 5},
                     "time": {"end_s": args.dt, "dt_s": args.dt, "max_dt_s": args.dt, "adaptive": False,
                              "write_interval_s": args.dt}})
    make_case(scene, case, progress=lambda *_: None)

    # replace the biconcave cell by a sphere (c0 = 2: z = R sqrt(1 - rho^2)) of the same radius
    radius = args.radius_um * UM
    sphere = RBCShape("sphere", 2 * radius, 2.0, 0.0, 0.0, membrane_thickness=0.2 * UM)
    mesh = mesh_meridian(ConstantProfile(2 * radius), [(sphere, 0.0)], -radius - 5 * UM, radius + 5 * UM,
                         size=args.size_um * UM, membrane_layers=args.layers,
                         membrane_cells_along=args.along)
    shutil.rmtree(case / "constant" / "polyMesh")
    write_wedge_polymesh(mesh, case / "constant" / "polyMesh")
    u_file = case / "0" / "U"
    u_file.write_text(re.sub(r"outlet\s*\{[^}]*\}", "outlet { type noSlip; }", u_file.read_text(), flags=re.S))

    # reference: the membrane shell mapped volume-preservingly onto a sphere whose outer radius is
    # smaller by the stretch (rho0^3 = rho^3 - Ro^3 + (Ro/stretch)^3), so the membrane is in
    # equal-biaxial in-plane stretch and thinner, an incompressible pre-stress
    poly = read_polymesh(case / "constant" / "polyMesh")
    ref = poly.points.copy()
    membrane_pts = set()
    cells_of = {}
    for face, own in enumerate(poly.owner):
        cells_of.setdefault(own, []).append(face)
    offsets = np.concatenate([[0], np.cumsum(poly.face_sizes)])
    membrane_cells = set(poly.cell_zones["membrane_0"].tolist())
    for face in range(len(poly.face_sizes)):
        sides = [poly.owner[face]] + ([poly.neighbour[face]] if face < len(poly.neighbour) else [])
        if any(c in membrane_cells for c in sides):
            membrane_pts.update(poly.face_points[offsets[face]:offsets[face + 1]].tolist())
    idx = np.array(sorted(membrane_pts))
    rho = np.linalg.norm(poly.points[idx], axis=1)
    r_out = radius
    rho0 = np.cbrt(rho**3 - r_out**3 + (r_out / args.stretch) ** 3)
    ref[idx] = poly.points[idx] * (rho0 / rho)[:, None]
    body = "\n".join(f"({x:.15g} {y:.15g} {z:.15g})" for x, y, z in ref)
    (case / "constant" / "pointReference").write_text(
        "FoamFile { version 2.0; format ascii; class vectorField; object pointReference; }\n"
        f"{len(ref)}\n(\n{body}\n)\n")

    if not args.point_prestress:
        # the exact deformation gradient of the mapping at each membrane cell centre: uniform
        # tension along the membrane, so any flow is the discretisation's, not a tension gradient's
        run_program("postProcess", case, ["-func", "writeCellCentres", "-time", "0"], env=built_env())
        centres = read_internal_field(case / "0" / "C")
        for name in ("C", "Cx", "Cy", "Cz"):
            (case / "0" / name).unlink()
        grad = np.tile(np.eye(3).ravel(), (len(centres), 1))
        cells = poly.cell_zones["membrane_0"]
        rho_c = np.linalg.norm(centres[cells], axis=1)
        lam_t = rho_c / np.cbrt(rho_c**3 - r_out**3 + (r_out / args.stretch) ** 3)
        e_r = centres[cells] / rho_c[:, None]
        stretch_tensor = (lam_t[:, None, None] * np.eye(3)
                          + (lam_t**-2 - lam_t)[:, None, None] * e_r[:, :, None] * e_r[:, None, :])
        grad[cells] = stretch_tensor.reshape(-1, 9)
        body = "\n".join("(" + " ".join(f"{v:.15g}" for v in row) + ")" for row in grad)
        (case / "0" / "F").write_text(
            "FoamFile { version 2.0; format ascii; class volTensorField; object F; }\n"
            "dimensions [0 0 0 0 0 0 0];\n"
            f"internalField nonuniform List<tensor> {len(grad)}\n(\n{body}\n)\n;\n"
            "boundaryField { \".*\" { type zeroGradient; } front { type wedge; } back { type wedge; } }\n")

    fv_solution = case / "system" / "fvSolution"
    text = fv_solution.read_text()
    for item in args.rbc:
        key, value = item.split("=", 1)
        text = re.sub(r"(\nRBC\s*\{)", rf"\1\n    {key} {value};", text, count=1)
    if args.relax_u is not None:
        text = re.sub(r"equations\s*\{\s*U\s+[0-9.eE+-]+;", f"equations {{ U {args.relax_u};", text)
    fv_solution.write_text(text)

    run_program("rbcFoam", case, env=built_env(), check=False)
    times = [p for p in case.iterdir() if p.is_dir() and re.fullmatch(r"[0-9.eE+-]+", p.name) and p.name != "0"]
    if not times:
        print("rbcFoam wrote no step; see", case / "log.rbcFoam")
        return 1
    t = max(times, key=lambda p: float(p.name))
    run_program("postProcess", case, ["-func", "writeCellCentres", "-time", t.name], env=built_env())
    centres = read_internal_field(t / "C")
    p = read_internal_field(t / "p", n_cells=len(centres))
    u = read_internal_field(t / "U", n_cells=len(centres))
    dist = np.linalg.norm(centres, axis=1)
    inner = dist < 0.7 * radius
    outer = (dist > 1.3 * radius) & (dist < 1.8 * radius)
    jump = p[inner].mean() - p[outer].mean()

    # thick-shell reference: radial equilibrium of the incompressible shell,
    # dp = int 2 (sigma_tt - sigma_rr) / rho drho, local stretch l = rho / rho0(rho)
    g0, c = scene["membrane"]["shear_modulus_Pa"], scene["membrane"]["yeoh_C_Pa"]
    r_in = radius - 0.2 * UM
    rho_q = np.linspace(r_in, radius, 2001)
    lam = rho_q / np.cbrt(rho_q**3 - radius**3 + (radius / args.stretch) ** 3)
    i1 = 2 * lam**2 + lam**-4
    w1 = g0 / 2 + 3 * c * (i1 - 3) ** 2
    sigma_diff = 2 * w1 * (lam**2 - lam**-4)
    thick_shell = float(np.trapezoid(2 * sigma_diff / rho_q, rho_q))
    tension = float(np.trapezoid(sigma_diff, rho_q))  # in-plane tension of the shell [N/m]
    mu = scene["fluid"]["plasma_viscosity_Pa_s"]
    u_max = float(np.linalg.norm(u, axis=1).max())
    print(f"case {case}")
    print(f"pressure jump {jump:.6g} Pa, thick-shell value {thick_shell:.6g} Pa, ratio {jump / thick_shell:.4f}")
    print(f"max |U| {u_max:.3g} m/s = {u_max / (tension / mu):.3g} of the relaxation speed T/mu "
          f"({tension / mu:.3g} m/s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
