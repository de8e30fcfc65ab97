"""Balanced forces in rbcFoam: a pre-stressed spherical cell at rest in quiescent plasma.

Prints the pressure jump of the first step against the thick-shell value and the largest spurious
velocity against the membrane relaxation speed T / μ (the case: foamrbc.verification.sphere; the
test tests/test_rbcfoam_verification.py asserts on the 6-layer numbers). Options vary the mesh
and the solver controls to see what the numbers depend on.

    .venv/bin/python benchmarks/rbcfoam_balanced_forces.py [--layers 6] [--stretch 1.05] [--dt 1e-5]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from foamrbc.foam import build, run_program
from foamrbc.foam.build import built_env
from foamrbc.verification.controls import set_rbc_controls
from foamrbc.verification.sphere import UM, measure_at_rest, write_prestressed_sphere


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stretch", type=float, default=1.05)
    ap.add_argument("--dt", type=float, default=1e-5)
    ap.add_argument("--radius-um", type=float, default=2.0)
    ap.add_argument("--size-um", type=float, default=0.3)
    ap.add_argument("--layers", type=int, default=3, help="cell layers across the membrane")
    ap.add_argument("--along", type=int, help="membrane cells along the meridian (default: from the size)")
    ap.add_argument("--point-prestress", action="store_true",
                    help="start from F fitted to the reference points (mesh-dependent, non-uniform tension) "
                         "instead of the exact equal-biaxial F at each cell centre")
    ap.add_argument("--rbc", action="append", default=[], metavar="KEY=VALUE",
                    help="set an entry of system/fvSolution's RBC dictionary (repeatable)")
    ap.add_argument("--relax-u", type=float, help="set the momentum relaxation factor")
    args = ap.parse_args()

    build(progress=lambda *_: None)
    case = Path(tempfile.mkdtemp(prefix="balanced-")) / "case"
    sphere = write_prestressed_sphere(case, radius=args.radius_um * UM, stretch=args.stretch,
                                      size=args.size_um * UM, membrane_layers=args.layers,
                                      cells_along=args.along, dt=args.dt,
                                      exact_prestress=not args.point_prestress)
    set_rbc_controls(case, dict(item.split("=", 1) for item in args.rbc), relax_u=args.relax_u)
    run_program("rbcFoam", case, env=built_env(), check=False)
    rest = measure_at_rest(sphere)
    exact = sphere.pressure_jump()
    speed = sphere.relaxation_speed()
    print(f"case {case}")
    print(f"pressure jump {rest.pressure_jump:.6g} Pa, thick-shell value {exact:.6g} Pa, "
          f"ratio {rest.pressure_jump / exact:.4f}")
    print(f"max |U| {rest.max_velocity:.3g} m/s = {rest.max_velocity / speed:.3g} of the relaxation speed "
          f"T/mu ({speed:.3g} m/s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
