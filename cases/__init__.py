"""foamrbc's built-in scenes (installed as the package data ``foamrbc.scenes``)."""
