"""Meshing: the meridian-plane mesh (gmsh), the wedge polyMesh writer, and measurements on it."""

from foamrbc.mesh.meridian import MembraneContours, MeridianMesh, membrane_contours, mesh_meridian

__all__ = ["MembraneContours", "MeridianMesh", "membrane_contours", "mesh_meridian"]
