"""OpenFOAM from Python: the environment, the source headers, the build, running programs.

foamrbc never asks the user to source an OpenFOAM ``bashrc``: :func:`runtime_env`
builds the environment of every OpenFOAM subprocess, and :func:`run_program`
runs one with its log kept and its ``FOAM FATAL ERROR`` turned into
:class:`foamrbc.errors.OpenFOAMError`.
"""

from .installation import OpenFOAMInstallation, find_installation
from .build import build, build_status, source_hash
from .runner import run_program, foam_fatal_message

__all__ = [
    "OpenFOAMInstallation",
    "find_installation",
    "build",
    "build_status",
    "source_hash",
    "run_program",
    "foam_fatal_message",
]
