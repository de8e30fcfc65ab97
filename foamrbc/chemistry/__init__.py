"""Hemoglobin–O2 chemistry: the MWC mechanism and the engines that run it.

`hemoglobin.yaml` is the single source of truth, loaded by
`load_mechanism()` into a `Mechanism`; the SciPy model, the generated Cantera
mechanisms and the flat coefficient files for the OpenFOAM ODE engine are
all built from that object.
"""

from .mechanism import DEFAULT_MECHANISM_PATH, Mechanism, MechanismError, load_mechanism

__all__ = ["DEFAULT_MECHANISM_PATH", "Mechanism", "MechanismError", "load_mechanism"]
