"""HPC: a study's workers as batch jobs, through dask-jobqueue (SLURM or PBS).

Each batch job is one Dask worker with one thread on one core (a case uses one core): ``jobs``
jobs run up to ``jobs`` cases at once. The scheduler runs where ``foamrbc sweep`` runs (a login
node, or better an interactive job), and the workers must see the study folder at the same path
(a shared file system) and have foamrbc and OpenFOAM (the job script starts ``python -m
distributed.cli.dask_worker`` with the Python that runs the sweep, unless ``python`` says another).
``job_script_prologue`` lines (``module load openfoam``, ``source .venv/bin/activate``) run first.

    foamrbc sweep study.yaml -o /scratch/me/study --cluster slurm --jobs 32 --walltime 04:00:00 \
        --queue compute --account proj42 --prologue 'module load openfoam/v1912'
    foamrbc sweep study.yaml -o DIR --cluster slurm ... --print-job-script   # see what would be submitted

What cannot be checked here is the batch system itself: the job script is (tests/unit/test_study_hpc.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import FoamrbcError

KINDS = ("slurm", "pbs")


@dataclass
class JobSpec:
    kind: str
    jobs: int = 1
    walltime: str = "04:00:00"
    memory: str = "4GB"
    queue: str | None = None
    account: str | None = None
    prologue: list[str] = field(default_factory=list)
    extra_directives: list[str] = field(default_factory=list)
    python: str | None = None
    local_directory: str | None = None


def _cluster_class(kind: str):
    if kind not in KINDS:
        raise FoamrbcError(f"--cluster {kind!r}: allowed: {', '.join(KINDS)}")
    try:
        import dask_jobqueue
    except ImportError:
        raise FoamrbcError("--cluster needs dask-jobqueue: pip install dask-jobqueue") from None
    return {"slurm": dask_jobqueue.SLURMCluster, "pbs": dask_jobqueue.PBSCluster}[kind]


def make_cluster(spec: JobSpec):
    """A dask-jobqueue cluster of ``spec.jobs`` one-core, one-thread workers (not yet scaled)."""
    if spec.jobs < 1:
        raise FoamrbcError(f"--jobs {spec.jobs}: allowed: an integer >= 1")
    cls = _cluster_class(spec.kind)
    kwargs = dict(cores=1, processes=1, memory=spec.memory, walltime=spec.walltime, queue=spec.queue,
                  job_script_prologue=spec.prologue, job_extra_directives=spec.extra_directives,
                  job_name="foamrbc", python=spec.python, local_directory=spec.local_directory)
    kwargs["account"] = spec.account
    if spec.kind == "pbs":
        kwargs["resource_spec"] = f"select=1:ncpus=1:mem={spec.memory}"
    return cls(**{k: v for k, v in kwargs.items() if v is not None})


def start_cluster(spec: JobSpec):
    """The cluster, asked for ``spec.jobs`` worker jobs (they start when the batch system runs them)."""
    cluster = make_cluster(spec)
    cluster.scale(jobs=spec.jobs)
    return cluster


def job_script(spec: JobSpec) -> str:
    """The batch script one worker job would be submitted with (nothing is submitted)."""
    cluster = make_cluster(spec)
    try:
        return cluster.job_script()
    finally:
        cluster.close()
