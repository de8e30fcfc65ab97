"""Studies: a sweep over scene keys, run one case per Dask task, summarised in one table and one report.

* :mod:`.sweep`: the sweep file and its combinations, each a validated scene;
* :mod:`.execute`: making and running the cases on Dask distributed (LocalCluster or a scheduler);
* :mod:`.hpc`: dask-jobqueue clusters (SLURM, PBS) for running on HPC;
* :mod:`.table`: the study's table, ``DIR/study.parquet``, rebuilt from the cases;
* :mod:`.report`: figures of the results against the swept keys.

User documentation: ``docs/reference/sweep.md``.
"""

from .sweep import Combination, Sweep, SweepError, build_sweep, load_sweep

__all__ = ["Combination", "Sweep", "SweepError", "build_sweep", "load_sweep"]
