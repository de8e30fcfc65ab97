"""The OpenFOAM case templates make-case renders (installed as ``foamrbc.templates``)."""
