"""`foamrbc run`: the run loop (:mod:`.loop`), the rbcFoam driver (:mod:`.solver`), remeshing
(:mod:`.remesh`) and the species' remap onto a new mesh (:mod:`.species_remap`)."""

from .loop import plasma_resistance, run_case, set_aside_incomplete_times

__all__ = ["plasma_resistance", "run_case", "set_aside_incomplete_times"]
