"""Mesh convergence and cost of the tweezers stretch: D_A and D_T at a force over mesh levels.

    python benchmarks/tweezers_levels.py [--shape seed] [--force 193] [--sizes 0.6 0.4 0.3]

Prints, per surface element size, the elements, D_A and D_T at the force, their change against the
next finer level, the wall time and the time per force step, all measured in this one run.
"""

from __future__ import annotations

import argparse
import time

from foamrbc.geometry.cells import rbc_shape
from foamrbc.mesh.cell3d import cell_mesh_3d
from foamrbc.solid.laws import YeohLaw
from foamrbc.tweezers.stretch import TweezersStretch

UM = 1e-6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--shape", default="seed", help="cell shape (seed, evans-fung)")
    parser.add_argument("--force", type=float, default=193.0, help="force at which D_A, D_T are compared [pN]")
    parser.add_argument("--step", type=float, default=30.0, help="force steps of the ramp [pN]")
    parser.add_argument("--sizes", type=float, nargs="+", default=[0.6, 0.4, 0.3], help="element sizes [um]")
    parser.add_argument("--mu0", type=float, default=11.3, help="mu0 [uN/m] (C = G0/30, h0 = 0.2 um)")
    args = parser.parse_args()
    g0 = args.mu0 / 0.2
    forces = [0.0] + [f for f in [args.step * k for k in range(1, 100)] if f < args.force] + [args.force]
    rows = []
    for size in args.sizes:
        mesh = cell_mesh_3d(rbc_shape(args.shape), size * UM)
        started = time.perf_counter()
        r = TweezersStretch(mesh, YeohLaw(g0, g0 / 30)).ramp(forces, log=None)
        seconds = time.perf_counter() - started
        rows.append((size, len(mesh.hexes), r.axial_um[-1], r.transverse_um[-1], seconds, seconds / (len(forces) - 1)))
        print(f"{size:.2f} um: {len(mesh.hexes)} hexahedra, D_A = {r.axial_um[-1]:.4f} um, "
              f"D_T = {r.transverse_um[-1]:.4f} um, {seconds:.0f} s", flush=True)
    print(f"\n{args.shape} cell at {args.force:g} pN, mu0 = {args.mu0:g} uN/m")
    print("| element [um] | hexahedra | D_A [um] | D_T [um] | dD_A to next finer | dD_T to next finer | wall [s] | per force step [s] |")
    print("|---|---|---|---|---|---|---|---|")
    for i, (size, n, da, dt, s, per) in enumerate(rows):
        nxt = rows[i + 1] if i + 1 < len(rows) else None
        dda = f"{(da / nxt[2] - 1) * 100:+.2f} %" if nxt else ""
        ddt = f"{(dt / nxt[3] - 1) * 100:+.2f} %" if nxt else ""
        print(f"| {size:.2f} | {n} | {da:.4f} | {dt:.4f} | {dda} | {ddt} | {s:.0f} | {per:.1f} |")


if __name__ == "__main__":
    main()
