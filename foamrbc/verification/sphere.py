"""A spherical red cell whose membrane is pre-stressed, at rest in quiescent plasma.

The membrane's reference sphere is smaller than the meshed one: each membrane point at distance ρ
from the centre has its reference at ρ0 with ρ0³ = ρ³ − R³ + (R/s)³ (volume-preserving, outer
stretch s), so the shell is in equal-biaxial tension and the enclosed cytosol must carry the
pressure jump of the radial equilibrium of the incompressible shell,

    Δp = ∫ 2 (σθθ − σρρ) / ρ dρ,   σθθ − σρρ = 2 W1 (λ² − λ⁻⁴),   λ = ρ / ρ0(ρ),

with no flow at all: the exact velocity is zero. The first step of rbcFoam on this case measures
whether the elastic force and the pressure gradient are discretized consistently at faces.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from foamrbc.case import make_case
from foamrbc.foam import run_program
from foamrbc.foam.build import built_env
from foamrbc.foam.fields import read_internal_field, write_tensor_field, write_vector_list
from foamrbc.geometry import ConstantProfile
from foamrbc.geometry.cells import RBCShape
from foamrbc.mesh.measure import read_polymesh, zone_points
from foamrbc.mesh.meridian import mesh_meridian
from foamrbc.mesh.polymesh import write_wedge_polymesh
from foamrbc.scene import resolve
from foamrbc.case.rbc_case import RbcCase
from foamrbc.verification.controls import set_rbc_controls

UM = 1e-6


@dataclass(frozen=True)
class PrestressedSphere:
    """A written case and what its exact answer depends on (SI units)."""

    case: Path
    radius: float
    thickness: float
    stretch: float
    shear_modulus: float
    yeoh_c: float
    viscosity: float

    def _stretch_profile(self, n: int = 4001):
        rho = np.linspace(self.radius - self.thickness, self.radius, n)
        lam = rho / np.cbrt(rho**3 - self.radius**3 + (self.radius / self.stretch) ** 3)
        i1 = 2 * lam**2 + lam**-4
        w1 = self.shear_modulus / 2 + 3 * self.yeoh_c * (i1 - 3) ** 2
        return rho, 2 * w1 * (lam**2 - lam**-4)

    def pressure_jump(self) -> float:
        """Exact cytosol − plasma pressure [Pa] (radial equilibrium, trapezoid on 4000 intervals)."""
        rho, sigma_diff = self._stretch_profile()
        return float(np.trapezoid(2 * sigma_diff / rho, rho))

    def tension(self) -> float:
        """In-plane tension of the shell [N/m], ∫ (σθθ − σρρ) dρ."""
        rho, sigma_diff = self._stretch_profile()
        return float(np.trapezoid(sigma_diff, rho))

    def relaxation_speed(self) -> float:
        """T / μ [m/s]: the speed at which the membrane would relax if nothing held it."""
        return self.tension() / self.viscosity


def write_prestressed_sphere(case: Path, *, radius: float = 2 * UM, stretch: float = 1.05,
                             size: float = 0.3 * UM, membrane_layers: int = 3,
                             cells_along: int | None = None, dt: float = 1e-5,
                             exact_prestress: bool = True) -> PrestressedSphere:
    """Write the case into ``case`` (which must not exist) and return its description.

    ``exact_prestress`` starts from the exact deformation gradient of the mapping at each membrane
    cell centre (uniform tension along the membrane); otherwise rbcFoam fits F to the reference
    points, which is mesh-dependent (tension varies by about ±1 % along the membrane).
    """
    case = Path(case)
    thickness = 0.2 * UM
    scene = resolve({"scene": "prestressed-sphere", "physics": {"frame": "ale"},
                     "capillary": {"radius_um": 2 * radius / UM, "start_um": -20, "end_um": 20},
                     "cells": {"count": 1, "radius_um": radius / UM, "mean_position_um": 0},
                     "mesh": {"size_um": size / UM, "upstream_margin_um": 5, "downstream_margin_um": 5},
                     "time": {"end_s": dt, "dt_s": dt, "max_dt_s": dt, "adaptive": False,
                              "write_interval_s": dt}})
    make_case(scene, case, progress=lambda *_: None)

    # the biconcave cell becomes a sphere (c0 = 2: z = R sqrt(1 - ρ²)) of the same radius, in a
    # closed tube: no-slip outlet, the inlet's p = 0 is the reference
    sphere = RBCShape("sphere", 2 * radius, 2.0, 0.0, 0.0, membrane_thickness=thickness)
    mesh = mesh_meridian(ConstantProfile(2 * radius), [(sphere, 0.0)], -radius - 5 * UM, radius + 5 * UM,
                         size=size, membrane_layers=membrane_layers, membrane_cells_along=cells_along)
    shutil.rmtree(case / "constant" / "polyMesh")
    write_wedge_polymesh(mesh, case / "constant" / "polyMesh")
    RbcCase(case).dictionary("0/U")["boundaryField", "outlet"] = {"type": "noSlip"}

    poly = read_polymesh(case / "constant" / "polyMesh")
    membrane_cells = poly.cell_zones["membrane_0"]
    points = zone_points(poly, "membrane_0")
    rho = np.linalg.norm(poly.points[points], axis=1)
    reference = poly.points.copy()
    reference[points] *= (_reference_radius(rho, radius, stretch) / rho)[:, None]
    write_vector_list(case / "constant" / "pointReference", "pointReference", reference)

    if exact_prestress:
        run_program("postProcess", case, ["-func", "writeCellCentres", "-time", "0"], env=built_env())
        centres = read_internal_field(case / "0" / "C")
        for name in ("C", "Cx", "Cy", "Cz"):
            (case / "0" / name).unlink()
        grad = np.tile(np.eye(3), (len(centres), 1, 1))
        rho_c = np.linalg.norm(centres[membrane_cells], axis=1)
        lam = rho_c / _reference_radius(rho_c, radius, stretch)
        e_r = centres[membrane_cells] / rho_c[:, None]
        # equal-biaxial stretch λ in the membrane plane, 1/λ² along the normal
        grad[membrane_cells] = (lam[:, None, None] * np.eye(3)
                                + (lam**-2 - lam)[:, None, None] * e_r[:, :, None] * e_r[:, None, :])
        write_tensor_field(case / "0" / "F", grad.reshape(-1, 9))

    set_rbc_controls(case, {"conserveVolume": False})
    return PrestressedSphere(case, radius, thickness, stretch,
                             scene["membrane"]["shear_modulus_Pa"], scene["membrane"]["yeoh_C_Pa"],
                             scene["fluid"]["plasma_viscosity_Pa_s"])


@dataclass(frozen=True)
class AtRest:
    """What the first step of rbcFoam gives on a PrestressedSphere."""

    pressure_jump: float   # mean p (cytosol, ρ < 0.7 R) − mean p (plasma, 1.3 R < ρ < 1.8 R) [Pa]
    max_velocity: float    # largest |U| anywhere [m/s]


def measure_at_rest(sphere: PrestressedSphere) -> AtRest:
    case = sphere.case
    times = [d for t, d in RbcCase(case).times() if t > 0]
    if not times:
        raise RuntimeError(f"rbcFoam wrote no step; see {case / 'log.rbcFoam'}")
    last = times[-1]
    run_program("postProcess", case, ["-func", "writeCellCentres", "-time", last.name], env=built_env())
    centres = read_internal_field(last / "C")
    p = read_internal_field(last / "p", n_cells=len(centres))
    u = read_internal_field(last / "U", n_cells=len(centres))
    dist = np.linalg.norm(centres, axis=1)
    inner = dist < 0.7 * sphere.radius
    outer = (dist > 1.3 * sphere.radius) & (dist < 1.8 * sphere.radius)
    return AtRest(float(p[inner].mean() - p[outer].mean()), float(np.linalg.norm(u, axis=1).max()))


def _reference_radius(rho, radius, stretch):
    return np.cbrt(rho**3 - radius**3 + (radius / stretch) ** 3)
