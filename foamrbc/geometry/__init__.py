"""Geometry of the problem: resting red blood cell shapes and capillary radius profiles."""

from foamrbc.geometry.capillary import (
    BottleneckProfile,
    ConstantProfile,
    EntranceProfile,
    RadiusProfile,
    TabulatedProfile,
    invivo_profile,
)
from foamrbc.geometry.cells import RBCShape, rbc_shape, shape_names

__all__ = [
    "BottleneckProfile",
    "ConstantProfile",
    "EntranceProfile",
    "RadiusProfile",
    "RBCShape",
    "TabulatedProfile",
    "invivo_profile",
    "rbc_shape",
    "shape_names",
]
