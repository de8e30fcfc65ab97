"""The case on disk: making it from a scene (:mod:`.make`, :mod:`.species`) and reading and
editing it afterwards (:class:`~foamrbc.case.rbc_case.RbcCase`, the one owner of its files)."""

from .make import application, is_camera, make_case, needs_mesh, write_templates

__all__ = ["application", "is_camera", "make_case", "needs_mesh", "write_templates"]
