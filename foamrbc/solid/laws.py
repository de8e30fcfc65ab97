"""Hyperelastic laws of the incompressible membrane solid, W = W(I1bar), for the 3D quasi-static solver.

The same two laws as rbcFoam's run-time selected ``mechanicalLaw`` classes
(``foamrbc/openfoam/src/foamrbc/mechanicalLaws``), with the same coefficients from the scene's
``membrane`` section:

    yeoh        W = G0/2 (I1 - 3) + C (I1 - 3)^3     (Yeoh 1993; C = G0/30 after Mills et al. 2004)
    neoHookean  W = G0/2 (I1 - 3)

The quasi-static solver needs the second derivative W11 as well, which the time-stepping solver does
not. Both implementations are held to the same exact answer (the inflated thick shell,
``foamrbc.verification.shell``), and the 3D-against-2D test compares them on one problem.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class YeohLaw:
    """W = G0/2 (I1 - 3) + C (I1 - 3)^3 [Pa]; C = 0 is the neo-Hookean solid."""

    shear_modulus: float
    yeoh_c: float = 0.0

    def __post_init__(self):
        if not self.shear_modulus > 0:
            raise ValueError(f"membrane shear modulus G0 must be > 0 Pa, got {self.shear_modulus!r}")
        if not self.yeoh_c >= 0:
            raise ValueError(f"Yeoh C must be >= 0 Pa, got {self.yeoh_c!r}")

    def W(self, i1):
        e = np.asarray(i1) - 3.0
        return 0.5 * self.shear_modulus * e + self.yeoh_c * e**3

    def W1(self, i1):
        e = np.asarray(i1) - 3.0
        return 0.5 * self.shear_modulus + 3.0 * self.yeoh_c * e**2

    def W11(self, i1):
        return 6.0 * self.yeoh_c * (np.asarray(i1) - 3.0)


def law_from_membrane(membrane: dict) -> YeohLaw:
    """The law of a scene's ``membrane`` section (SI: Pa)."""
    if membrane.get("area_modulus_Pa", 0.0):
        raise ValueError(f"membrane.area_modulus_Pa = {membrane['area_modulus_Pa']!r}: the 3D solver has no area "
                         "term; use 0 (the seed's solid) here, the area term is rbcFoam's")
    law = membrane["law"]
    if law == "yeoh":
        return YeohLaw(membrane["shear_modulus_Pa"], membrane["yeoh_C_Pa"])
    if law == "neoHookean":
        return YeohLaw(membrane["shear_modulus_Pa"], 0.0)
    raise ValueError(f"membrane.law = {law!r}: the 3D solver knows yeoh and neoHookean")
