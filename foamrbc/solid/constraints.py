"""Scalar constraints h(x) = value(x) - target = 0 on the membrane, enforced by an augmented Lagrangian.

For a fixed multiplier mu the constraint adds  kappa/2 h^2 + mu h  to the energy; its force is
lambda grad h with lambda = kappa h + mu, the multiplier's current estimate, and mu is updated to
lambda between converged minimisations (Uzawa) until |h| is below the constraint's tolerance.

Two constraints are used:
- ``CavityVolume``: the enclosed cytosol keeps its volume; lambda = -p, the cavity pressure.
- ``PatchPosition``: the load-weighted mean position of a loaded patch along a direction is
  prescribed; lambda = -F, the total force of the patch's load pattern. Prescribing the position
  and reading the force is displacement control: it converges where the membrane is softest
  (the disc unfolding at small forces), where prescribing the force makes Newton wander.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .enclosed_volume import EnclosedVolume


@dataclass
class CavityVolume:
    volume: EnclosedVolume
    target: float
    kappa: float  # [energy / volume^2]
    tolerance: float  # on |V/V0 - 1|
    multiplier: float = 0.0

    def value(self, x):
        return self.volume.value(x)

    def gradient(self, x):
        return self.volume.gradient(x)

    def hessian(self, x):
        return self.volume.hessian(x)

    def satisfied(self, x) -> bool:
        return abs(self.value(x) / self.target - 1.0) <= self.tolerance


@dataclass
class PatchPosition:
    pattern: np.ndarray  # (n_dofs) load pattern with unit total force along the direction
    target: float
    kappa: float  # [force / length]
    tolerance: float  # on |h| [length]
    multiplier: float = 0.0

    def value(self, x):
        return float(self.pattern @ x.ravel())

    def gradient(self, x):
        return self.pattern

    def hessian(self, x):
        return None

    def satisfied(self, x) -> bool:
        return abs(self.value(x) - self.target) <= self.tolerance
