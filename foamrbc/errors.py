"""Exceptions that carry what the user needs to fix a problem."""

from __future__ import annotations


class FoamrbcError(Exception):
    """Base class: every foamrbc error has a message a researcher can act on."""

    exit_code = 1


class SceneError(FoamrbcError):
    """An invalid scene: names the key, the value found and what is allowed."""

    exit_code = 2

    def __init__(self, key: str, value: object, allowed: str):
        self.key, self.value, self.allowed = key, value, allowed
        super().__init__(f"scene key '{key}': got {value!r}; allowed: {allowed}")


class UsageError(FoamrbcError):
    """A command-line option's value that foamrbc cannot use: names the option, the value and why."""

    exit_code = 2


class OpenFOAMError(FoamrbcError):
    """An OpenFOAM program failed; carries its FOAM FATAL ERROR text and log path."""

    def __init__(self, program: str, message: str, log: str | None = None):
        self.program, self.foam_message, self.log = program, message, log
        where = f" (log: {log})" if log else ""
        super().__init__(f"{program} failed{where}:\n{message}")


class BuildError(FoamrbcError):
    """Compiling foamrbc's C++ failed or its toolchain is missing."""


class MissingPhysicsError(FoamrbcError):
    """The scene asks for physics that this version of foamrbc cannot run yet."""
