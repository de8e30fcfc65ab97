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
  foamrbc sweep study.yaml -o runs/study  a study: one case per combination of swept keys, on Dask
  foamrbc report runs/study               the study's table against the swept keys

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
    if mesh and "checkMesh" in mesh:  # the 3D tweezers cell
        zones = ", ".join(f"{k} {v}" for k, v in mesh["cells"].items())
        print(f"case {args.output}: 3D cell, {zones}; checkMesh: {mesh['checkMesh']}")
    elif mesh:
        zones = ", ".join(f"{k} {v}" for k, v in mesh["cells"].items())
        print(f"case {args.output}: {mesh['n_cells']} cells ({zones}); "
              f"meshed in {summary['seconds']['total']:.1f} s; solver {summary['application']}")
    else:
        print(f"case {args.output}: no mesh needed for scene '{scene['scene']}'")
    return 0


def _cmd_run(args) -> int:
    from .run import run_case

    run_case(Path(args.case), restart=args.restart, processes=args.np, end_s=args.end_s)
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


SWEEP_HELP = """\
Run a study: one case per combination of the swept scene keys, on Dask distributed.

SWEEP.yaml names a base scene (built-in or a file) and the keys to vary:

  sweep: radius-velocity
  base: smoke
  set: {time.end_s: 0.0004}                           # the same in every case
  vary:
    capillary.radius_um: [3.0, 3.5, 4.0]              # a list
    flow.mean_velocity_m_s: {log: [2e-4, 2e-3], n: 4} # or {linear: [a, b], n: N}
    zip: {time.dt_s: [1e-4, 5e-5], time.max_dt_s: [1e-4, 5e-5]}   # keys that change together

Every combination is validated as a scene before anything runs (exit code 2, naming the key, the
value and the combination). Cases go to DIR/cases/NAME (NAME from the values); the table to
DIR/study.parquet (pandas.read_parquet). Running it again skips finished cases, resumes
interrupted ones and leaves failed ones (their reason is in the table) unless --retry-failed.
Workers: a LocalCluster of one single-threaded worker per core (--workers N), a running Dask
scheduler (--scheduler tcp://HOST:PORT), or SLURM/PBS jobs (--cluster slurm|pbs, dask-jobqueue).
Reference: docs/reference/sweep.md.
"""


def _cmd_sweep(args) -> int:
    from .study import load_sweep

    sweep = load_sweep(args.sweep)
    spec = None
    if args.cluster:
        from .study.hpc import JobSpec

        spec = JobSpec(args.cluster, jobs=args.jobs, walltime=args.walltime, memory=args.memory, queue=args.queue,
                       account=args.account, prologue=args.prologue or [], extra_directives=args.job_extra or [])
    if args.print_job_script:
        if spec is None:
            print("foamrbc: error: --print-job-script needs --cluster slurm|pbs", file=sys.stderr)
            return 2
        from .study.hpc import job_script

        print(job_script(spec))
        return 0
    if args.check:
        print(f"study {sweep.name}: {len(sweep.combinations)} valid cases over {', '.join(sweep.keys)}")
        for c in sweep.combinations:
            print(f"  {c.name}")
        return 0
    if args.output is None:
        print("foamrbc: error: -o DIR is required (the study folder)", file=sys.stderr)
        return 2
    from .study.execute import run_study

    cluster = None
    if spec is not None:
        from .study.hpc import start_cluster

        cluster = start_cluster(spec)
    try:
        outcome = run_study(sweep, args.output, scheduler=args.scheduler, workers=args.workers, cluster=cluster,
                            retry_failed=args.retry_failed, restart=args.restart)
    finally:
        if cluster is not None:
            cluster.close()
    return 1 if outcome.failed else 0


def _cmd_report(args) -> int:
    from .post.report import write_report
    from .study.execute import is_study

    if len(args.cases) == 1 and is_study(Path(args.cases[0])):
        from .study.report import write_study_report

        index = write_study_report(Path(args.cases[0]), args.output)
        print(f"report: {index}")
        return 0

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
    s.add_argument("--end-s", type=float, metavar="T",
                   help="run to this end time [s] instead of the scene's: a run that finished at its end time "
                        "goes on from its last written time, results kept (rbcFoam runs)")
    s.add_argument("--np", type=int, default=1, metavar="N",
                   help="processes: plasma-only scenes decompose the mesh and run simpleFoam under mpirun; "
                        "the tweezers scene assembles and factorises on N threads; scenes with red cells refuse N > 1 "
                        "(rbcFoam is serial). Default 1")
    s.set_defaults(func=_cmd_run)

    s = sub.add_parser("build", help="compile foamrbc's OpenFOAM code (cached by a hash of the sources)")
    s.add_argument("--force", action="store_true", help="rebuild even if the cached build is current")
    s.set_defaults(func=_cmd_build)

    s = sub.add_parser("doctor", help="report OpenFOAM, the solver build and the Python dependencies")
    s.set_defaults(func=_cmd_doctor)

    s = sub.add_parser("sweep", help="a study: every combination of swept scene keys as a case, run on Dask",
                       description=SWEEP_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    s.add_argument("sweep", metavar="SWEEP.yaml", help="the sweep file (base scene and keys to vary)")
    s.add_argument("-o", "--output", type=Path, metavar="DIR", help="the study folder (made, or resumed)")
    s.add_argument("--check", action="store_true", help="validate every combination and list the cases; run nothing")
    s.add_argument("--workers", type=int, metavar="N", help="LocalCluster workers (default: one per core)")
    s.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler, e.g. tcp://10.0.0.1:8786 "
                   "(its workers must see DIR at the same path)")
    s.add_argument("--retry-failed", action="store_true", help="run the cases that failed before again")
    s.add_argument("--restart", action="store_true", help="delete the study's cases and run them all again")
    hpc = s.add_argument_group("HPC (dask-jobqueue): one batch job per worker, one core each")
    hpc.add_argument("--cluster", choices=("slurm", "pbs"), help="start the workers as SLURM or PBS jobs")
    hpc.add_argument("--jobs", type=int, default=4, metavar="N", help="worker jobs to ask for (default 4)")
    hpc.add_argument("--walltime", default="04:00:00", help="wall time of each job (default 04:00:00)")
    hpc.add_argument("--memory", default="4GB", help="memory of each job (default 4GB)")
    hpc.add_argument("--queue", help="partition (SLURM) or queue (PBS)")
    hpc.add_argument("--account", help="account/project to charge")
    hpc.add_argument("--prologue", action="append", metavar="LINE",
                     help="a shell line run before the worker starts, e.g. 'module load openfoam' (repeatable)")
    hpc.add_argument("--job-extra", action="append", metavar="DIRECTIVE",
                     help="an extra #SBATCH/#PBS directive, e.g. '--constraint=cpu' (repeatable)")
    hpc.add_argument("--print-job-script", action="store_true", help="print the job script and exit")
    s.set_defaults(func=_cmd_sweep)

    s = sub.add_parser("report", help="figures and renders of one or more cases, or of a study (HTML)")
    s.add_argument("cases", nargs="+", metavar="CASE",
                   help="one or more cases (compared on shared axes), or one study folder (foamrbc sweep -o DIR)")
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
