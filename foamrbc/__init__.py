"""foamrbc: red blood cells in a pulmonary capillary, with OpenFOAM.

Python generates OpenFOAM cases for a scene, drives the runs, post-processes
and reports; the numerics that must be fast run in OpenFOAM (C++ sources in
``foamrbc/openfoam``).
"""

__version__ = "0.1.0"
