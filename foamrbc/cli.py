"""The `foamrbc` command: make-case, run, build, doctor, scenes."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .errors import FoamrbcError

EPILOG = """\
typical use:
  foamrbc scenes                          list the built-in scenes
  foamrbc make-case capillary-1 -o runs/c1
  foamrbc run runs/c1                     build the solver if needed, run, resume
  foamrbc doctor                          what OpenFOAM, build and Python deps were found

A SCENE is a built-in name (see `foamrbc scenes`) or a YAML file; every key has
a default from the seed paper (Mauroy, "Following red blood cells in a
pulmonary capillary"). Invalid scenes exit with code 2 and name the key.
"""


def _cmd_scenes(args) -> int:
    from .resources import scenes_dir
    from .scene import builtin_scenes

    import yaml

    for name in builtin_scenes():
        raw = yaml.safe_load((scenes_dir() / f"{name}.yaml").read_text()) or {}
        print(f"{name:20s} {raw.get('description', '').strip().splitlines()[0] if raw.get('description') else ''}")
    return 0


def _cmd_make_case(args) -> int:
    from .case import make_case
    from .scene import load_scene

    scene = load_scene(args.scene)
    summary = make_case(scene, args.output, force=args.force, progress=print)
    mesh = summary.get("mesh")
    if mesh:
        zones = ", ".join(f"{k} {v}" for k, v in mesh["cells"].items())
        print(f"case {args.output}: {mesh['n_cells']} cells ({zones}); "
              f"meshed in {summary['seconds']['total']:.1f} s; solver {summary['application']}")
    else:
        print(f"case {args.output}: no mesh needed for scene '{scene['scene']}'")
    return 0


def _cmd_run(args) -> int:
    from .run import run_case

    run_case(Path(args.case), restart=args.restart)
    return 0


def _cmd_build(args) -> int:
    from .foam import build

    bd = build(force=args.force, progress=print)
    record = json.loads(bd.record.read_text())
    print(f"built {', '.join(record['programs'] + record['libraries'])} in {bd.root} (hash {record['hash']})")
    return 0


def _cmd_doctor(args) -> int:
    from .doctor import doctor

    return doctor()


def _cmd_report(args) -> int:
    from .post.report import write_report

    positions = [x * 1e-6 for x in args.at] if args.at else None
    index = write_report([Path(c) for c in args.cases], args.output, positions_m=positions)
    print(f"report: {index}")
    return 0


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="foamrbc",
        description="Follow red blood cells through a capillary with OpenFOAM: deformable cells (Yeoh "
        "membrane, viscous cytosol) in Stokes plasma flow on a camera mesh, and their oxygen uptake.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    from . import __version__

    p.add_argument("--version", action="version", version=f"foamrbc {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    s = sub.add_parser("scenes", help="list the built-in scenes")
    s.set_defaults(func=_cmd_scenes)

    s = sub.add_parser("make-case", help="write an OpenFOAM case for a scene (mesh, dictionaries, fields)")
    s.add_argument("scene", metavar="SCENE", help="built-in scene name or YAML file")
    s.add_argument("-o", "--output", required=True, type=Path, metavar="CASE", help="case directory to create")
    s.add_argument("--force", action="store_true", help="replace CASE if it exists")
    s.set_defaults(func=_cmd_make_case)

    s = sub.add_parser("run", help="run a case made by make-case (builds the solver if needed; resumes)")
    s.add_argument("case", metavar="CASE", help="case directory")
    s.add_argument("--restart", action="store_true", help="discard previous results and start again")
    s.set_defaults(func=_cmd_run)

    s = sub.add_parser("build", help="compile foamrbc's OpenFOAM code (cached by a hash of the sources)")
    s.add_argument("--force", action="store_true", help="rebuild even if the cached build is current")
    s.set_defaults(func=_cmd_build)

    s = sub.add_parser("doctor", help="report OpenFOAM, the solver build and the Python dependencies")
    s.set_defaults(func=_cmd_doctor)

    s = sub.add_parser("report", help="figures and renders of one or more cases (HTML)")
    s.add_argument("cases", nargs="+", metavar="CASE", help="one or more cases (compared on shared axes)")
    s.add_argument("-o", "--output", type=Path, default=None, metavar="DIR",
                   help="report folder (default: CASE/report for one case, ./report for several)")
    s.add_argument("--at", type=float, nargs="+", metavar="X_UM",
                   help="cell positions [um] near which to render (default: first, middle, last output)")
    s.set_defaults(func=_cmd_report)
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        return args.func(args)
    except FoamrbcError as exc:
        print(f"foamrbc: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("foamrbc: interrupted; what was written is kept (run again to resume)", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
