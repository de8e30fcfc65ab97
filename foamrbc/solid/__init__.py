"""The quasi-static membrane solid in 3D: trilinear hexahedra, the mechanical laws, Newton's method.

Used by the optical-tweezers scene (``foamrbc/tweezers``), where the cell is at rest under the bead
forces: no plasma, and the cytosol reduces to one pressure that keeps the enclosed volume.
"""
