"""Inflation of a thick-walled incompressible Yeoh spherical shell by an internal pressure.

The verification case of rbcFoam's elastic stress under large strain: a spherical shell
A < ρ < B (zone ``membrane_0``) around a fluid cavity (zone ``cytosol_0``) in a fluid
(zone ``plasma``), on a structured polar mesh of the meridian plane written as a wedge.
The cavity is fed through a source sphere ρ = ε (patch ``inlet``, p = P) and the
outer fluid ends on a far sphere (patch ``outlet``, p = 0); both spheres are pinned
(``meshMotion { fixedPatches (inlet outlet); }``). At rest, the pressure is P in the cavity
and 0 outside, and the shell carries the jump.

Exact answer (the quasi-static state, independent of the viscosities): with the
incompressible radial map ρ0³ = ρ³ − a³ + A³ (a, b the deformed inner and outer radii,
b³ = a³ − A³ + B³), the hoop stretch λ = ρ/ρ0 and the deviatoric Yeoh stress
τ = 2 W1 dev(B̄), W1 = G0/2 + 3 C (I1 − 3)², I1 = 2λ² + λ⁻⁴, radial equilibrium
dσrr/dρ = 2 (σθθ − σrr)/ρ gives

    P = ∫_a^b 2 · 2 W1(λ) (λ² − λ⁻⁴) / ρ dρ,

which :func:`inflation_pressure` integrates and :func:`outer_radius` inverts.

With the law's area term (``membrane.area_modulus_Pa`` K; rbcFoam's ``areaModulus``) the layer's
area stretch is Js = λ² (the radial map is equibiaxial in the shell's plane, the normal radial)
and the term adds the in-plane tension K (Js − 1) Js to σθθ − σrr, so

    P = ∫_a^b 2 [2 W1(λ) (λ² − λ⁻⁴) + K (λ² − 1) λ²] / ρ dρ.
"""

from __future__ import annotations

import math
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from foamrbc.mesh.meridian import MeridianMesh
from foamrbc.solid.laws import YeohLaw
from foamrbc.case.rbc_case import RbcCase

UM = 1e-6

# Geometry of the suggested set-up [m]: source sphere, shell, far sphere.
SOURCE_RADIUS = 0.6 * UM
INNER_RADIUS = 1.0 * UM
OUTER_RADIUS = 1.5 * UM
FAR_RADIUS = 6.0 * UM


# -- the exact quasi-static answer --------------------------------------------------


def yeoh_w1(i1, shear_modulus: float, yeoh_c: float):
    """dW/dI1 of W = G0/2 (I1 − 3) + C (I1 − 3)³ [Pa] (the law of ``foamrbc.solid.laws``)."""
    return YeohLaw(shear_modulus, yeoh_c).W1(i1)


def inflation_pressure(b: float, *, shear_modulus: float, yeoh_c: float, area_modulus: float = 0.0,
                       inner_radius: float = INNER_RADIUS, outer_radius: float = OUTER_RADIUS) -> float:
    """Internal pressure [Pa] that holds the shell A..B at deformed outer radius b (quasi-static)."""
    big_a, big_b = inner_radius, outer_radius
    a3 = b**3 - big_b**3 + big_a**3
    if a3 <= 0:
        raise ValueError(f"outer radius {b!r} m compresses the cavity to nothing")
    a = math.cbrt(a3)
    # the integrand is smooth on [a, b]: 64-point Gauss-Legendre is exact to round-off
    nodes, weights = np.polynomial.legendre.leggauss(64)
    rho = 0.5 * (a + b) + 0.5 * (b - a) * nodes
    lam = rho / np.cbrt(rho**3 - a3 + big_a**3)
    i1 = 2 * lam**2 + lam**-4
    tension = 2 * yeoh_w1(i1, shear_modulus, yeoh_c) * (lam**2 - lam**-4) + area_modulus * (lam**2 - 1) * lam**2
    integrand = 2 * tension / rho
    return float(0.5 * (b - a) * np.dot(weights, integrand))


def outer_radius(pressure: float, *, shear_modulus: float, yeoh_c: float, area_modulus: float = 0.0,
                 inner_radius: float = INNER_RADIUS, outer_radius: float = OUTER_RADIUS) -> float:
    """Deformed outer radius b [m] of the shell under the internal pressure P (inverse of the above).

    Raises ValueError if P(b) is not monotonic up to the answer (a neo-Hookean-like limit point:
    the pressure-controlled quasi-static state is then not unique).
    """
    from scipy.optimize import brentq

    kw = dict(shear_modulus=shear_modulus, yeoh_c=yeoh_c, area_modulus=area_modulus, inner_radius=inner_radius,
              outer_radius=outer_radius)
    if pressure == 0:
        return outer_radius
    hi = 1.05 * outer_radius
    while inflation_pressure(hi, **kw) < pressure:
        hi *= 1.2
        if hi > 100 * outer_radius:
            raise ValueError(f"no outer radius below 100 B holds the pressure {pressure!r} Pa")
    grid = np.linspace(outer_radius, hi, 200)
    values = np.array([0.0] + [inflation_pressure(b, **kw) for b in grid[1:]])
    if np.any(np.diff(values[values <= 1.01 * pressure]) <= 0):
        raise ValueError(f"P(b) is not increasing below {pressure!r} Pa: the inflation has a limit point")
    return float(brentq(lambda b: inflation_pressure(b, **kw) - pressure, outer_radius, hi, xtol=1e-18, rtol=1e-14))


# -- the mesh -----------------------------------------------------------------------


def _graded_steps(length: float, first: float, cap, growth: float) -> np.ndarray:
    """Steps from one end of a segment of ``length``: ``first``, then ×``growth`` up to ``cap(position)``,
    all scaled so that they add up to ``length`` exactly."""
    steps, pos = [], 0.0
    step = first
    while pos < length:
        steps.append(step)
        pos += step
        step = min(step * growth, cap(pos))
    steps = np.array(steps)
    if len(steps) > 1 and steps[-1] < 0.5 * steps[-2]:  # fold a sliver into its neighbour
        steps[-2] += steps[-1]
        steps = steps[:-1]
    return steps * (length / steps.sum())


def shell_radii(layers: int, angular_cells: int, *, source_radius=SOURCE_RADIUS, inner_radius=INNER_RADIUS,
                outer_radius=OUTER_RADIUS, far_radius=FAR_RADIUS, growth: float = 1.2,
                max_aspect: float = 1.5) -> tuple[np.ndarray, dict]:
    """Radial node positions: a graded cavity, ``layers`` uniform layers across the shell, graded fluid.

    Cells next to the shell are as deep as a shell layer; away from it they grow by ``growth`` per
    cell but never get deeper than ``max_aspect`` times their arc length ρ Δφ (nor, inside, than
    that near the small source sphere), so the cells stay near-square.
    """
    if not 0 < source_radius < inner_radius < outer_radius < far_radius:
        raise ValueError("radii must satisfy 0 < source < inner < outer < far")
    if layers < 1 or angular_cells < 2 or angular_cells % 2:
        raise ValueError("layers must be >= 1 and angular_cells even (a node on the equator) and >= 2")
    h = (outer_radius - inner_radius) / layers
    dphi = math.pi / angular_cells
    cavity = _graded_steps(inner_radius - source_radius, h,
                           lambda s: max_aspect * (inner_radius - s) * dphi, growth)
    fluid = _graded_steps(far_radius - outer_radius, h,
                          lambda s: max_aspect * (outer_radius + s) * dphi, growth)
    cavity_nodes = inner_radius - np.concatenate([[0.0], np.cumsum(cavity)])[::-1]
    cavity_nodes[0] = source_radius
    shell_nodes = np.linspace(inner_radius, outer_radius, layers + 1)
    fluid_nodes = outer_radius + np.concatenate([[0.0], np.cumsum(fluid)])
    fluid_nodes[-1] = far_radius
    radii = np.concatenate([cavity_nodes[:-1], shell_nodes, fluid_nodes[1:]])
    n_cavity = len(cavity_nodes) - 1
    zones = {"cytosol_0": (0, n_cavity), "membrane_0": (n_cavity, n_cavity + layers),
             "plasma": (n_cavity + layers, len(radii) - 1)}
    return radii, zones


def shell_mesh(layers: int = 4, angular_cells: int | None = None, **radii_kw) -> MeridianMesh:
    """Structured polar meridian mesh of the shell case: radii × angles 0..π, CCW quads.

    ``angular_cells`` defaults to 8 × layers (cells of the shell about square). Boundary: the
    source sphere is ``inlet``, the far sphere ``outlet``; the axis (φ = 0, π) gets no patch.
    """
    if angular_cells is None:
        angular_cells = 8 * layers
    radii, zones = shell_radii(layers, angular_cells, **radii_kw)
    phi = np.linspace(0.0, math.pi, angular_cells + 1)
    nr, nphi = len(radii), len(phi)
    x = radii[:, None] * np.cos(phi)[None, :]
    r = radii[:, None] * np.sin(phi)[None, :]
    x[:, 0], x[:, -1] = radii, -radii  # exactly on the axis at both ends
    r[:, 0] = r[:, -1] = 0.0
    points = np.column_stack([x.ravel(), r.ravel()])
    index = np.arange(nr * nphi).reshape(nr, nphi)
    # (ρ_i, φ_j) → (ρ_i+1, φ_j) → (ρ_i+1, φ_j+1) → (ρ_i, φ_j+1) is counter-clockwise in (x, r)
    quads = np.column_stack([index[:-1, :-1].ravel(), index[1:, :-1].ravel(),
                             index[1:, 1:].ravel(), index[:-1, 1:].ravel()])
    zone_of_layer = np.empty(nr - 1, dtype=object)
    for name, (lo, hi) in zones.items():
        zone_of_layer[lo:hi] = name
    zone = list(np.repeat(zone_of_layer, nphi - 1))
    boundary = {
        "inlet": np.column_stack([index[0, 1:], index[0, :-1]]),
        "outlet": np.column_stack([index[-1, :-1], index[-1, 1:]]),
    }
    return MeridianMesh(points=points, faces=list(quads), zone=zone, boundary=boundary,
                        info={"structured": (nr - 1, angular_cells), "layers": layers, "radii": radii})


# -- the case -----------------------------------------------------------------------


@dataclass
class ShellCase:
    """What a made shell case is: its load, exact answer and mesh."""

    case: Path
    pressure_Pa: float
    exact_outer_radius_m: float
    layers: int
    angular_cells: int
    n_cells: int
    shear_modulus_Pa: float
    yeoh_C_Pa: float
    area_modulus_Pa: float = 0.0
    inner_radius_m: float = INNER_RADIUS
    outer_radius_m: float = OUTER_RADIUS
    viscosity_Pa_s: float = 0.0
    source_radius_m: float = SOURCE_RADIUS
    info: dict = field(default_factory=dict)


def _template_scene(shear_modulus, yeoh_c, area_modulus, end_s, dt_s, max_dt_s):
    from foamrbc.scene import resolve

    # any small rbcFoam scene: only its dictionaries are kept, the mesh is replaced
    return resolve({"scene": "shell-inflation", "physics": {"frame": "ale"},
                    "capillary": {"radius_um": 3.0, "start_um": -10, "end_um": 10},
                    "cells": {"count": 1, "radius_um": 1.5, "mean_position_um": 0},
                    "membrane": {"law": "yeoh", "shear_modulus_Pa": shear_modulus, "yeoh_C_Pa": yeoh_c,
                                 "area_modulus_Pa": area_modulus},
                    "mesh": {"size_um": 0.6, "upstream_margin_um": 2, "downstream_margin_um": 2},
                    "time": {"end_s": end_s, "dt_s": dt_s, "max_dt_s": max_dt_s, "adaptive": True,
                             "write_interval_s": end_s}})


def make_shell_case(case, *, stretch: float | None = None, pressure: float | None = None, layers: int = 4,
                    angular_cells: int | None = None, shear_modulus: float = 56.5, yeoh_c: float = 56.5 / 30,
                    area_modulus: float = 0.0,
                    viscosity: float | dict = 1e-3, end_s: float = 0.01, dt_s: float = 1e-5,
                    max_dt_s: float = 2e-4, tolerance: float = 1e-3, residual_tolerance: float | None = None,
                    elastic_viscosity_factor: float = 1.0, velocity_scale: float | None = None,
                    source_radius: float = SOURCE_RADIUS, far_radius: float = FAR_RADIUS) -> ShellCase:
    """Write the shell-inflation case into ``case`` (which must not exist or be empty).

    The load is ``pressure`` [Pa], or the exact pressure for an outer-radius ``stretch`` b/B.
    ``viscosity`` [Pa s], one value for the three zones (or a dict by zone), sets only how fast the
    quasi-static state is approached, not the state: with 1e-3 Pa s the relaxation time is about
    1.5 ms (85 μ/G0), set mostly by the inflow through the source sphere (see below).
    ``tolerance`` is rbcFoam's outerTolerance and (unless ``residual_tolerance`` is given)
    residualTolerance; ``elastic_viscosity_factor`` is RBC.elasticViscosityFactor. ``velocity_scale`` [m/s], the
    floor of the outer iterations' relative velocity change, defaults to G0 (B − A)/μ/100.

    Choices, measured on this case (10 % stretch, 4 layers, 32 angles; see the report in
    benchmarks/rbcfoam_shell_inflation.py):

    - one viscosity everywhere: a 10× or 100× lower cytosol viscosity makes the approach faster
      but the velocity gradients next to the viscosity jump (the normal viscous stress jumps there
      in radial flow) corrupt the integrated F: det F drifted to 0.96..1.11 and the shell's volume
      by +2 % (uniform viscosity: 0.97..1.01, −0.6 %);
    - p = P at the source sphere with pressureInletVelocity (u from the face flux): the face flux
      there apparently follows the first cell's velocity (Rhie–Chow with the cell's H), so the inflow
      u ~ 1/ρ² costs a pressure drop of about 12 μ u/ε at the source — a resistance that sets the
      relaxation time, so ε is large (0.6 µm; 0.2 µm was about 6× slower). zeroGradient does the
      same, slightly worse;
    - tolerance 1e-3 instead of 1e-6: same state (b within 3e-5 of a 1e-4 run at 10 %), 2-3×
      fewer outer iterations; nOuterCorrectors 40, so that a step that will not converge is
      retried soon;
    - at 30 % stretch (the Yeoh law stiffens): elastic_viscosity_factor 2 and residual_tolerance
      1e-2. With the defaults the outer iterations failed at steps above ~2e-5 s (161 retries,
      8.8 min to 10 ms); the normalised momentum residual floors at ~1e-3 as the shell comes to
      rest (OpenFOAM normalises by the solution's own size), so the velocity-change criterion is
      the one that decides there; over-damping the positions' fixed point does not change the
      converged state. With both: 2 retries, 70 s to 20 ms;
    - every step written, the last two kept (purgeWrite): with adjustableRunTime a step retried
      at the write time could step over it and leave the final state unwritten.
    """
    from foamrbc.case import make_case
    from foamrbc.mesh.polymesh import write_wedge_polymesh

    case = Path(case)
    kw = dict(shear_modulus=shear_modulus, yeoh_c=yeoh_c, area_modulus=area_modulus)
    if (stretch is None) == (pressure is None):
        raise ValueError("give exactly one of stretch and pressure")
    if pressure is None:
        pressure = inflation_pressure(stretch * OUTER_RADIUS, **kw)
    exact = outer_radius(pressure, **kw)
    mu = viscosity if isinstance(viscosity, dict) else dict.fromkeys(("plasma", "cytosol", "membrane"), viscosity)
    if velocity_scale is None:
        velocity_scale = shear_modulus * (OUTER_RADIUS - INNER_RADIUS) / max(mu.values()) / 100

    scene = _template_scene(shear_modulus, yeoh_c, area_modulus, end_s, dt_s, max_dt_s)
    if case.exists() and any(case.iterdir()):
        raise FileExistsError(f"{case} exists and is not empty")
    with tempfile.TemporaryDirectory(prefix="shell-template-") as tmp:
        make_case(scene, Path(tmp) / "case", progress=lambda *_: None)
        case.mkdir(parents=True, exist_ok=True)
        for item in ("0", "constant", "system", "scene.yaml"):
            src = Path(tmp) / "case" / item
            (shutil.copytree if src.is_dir() else shutil.copy)(src, case / item)
    mesh = shell_mesh(layers, angular_cells, source_radius=source_radius, far_radius=far_radius)
    shutil.rmtree(case / "constant" / "polyMesh")
    summary = write_wedge_polymesh(mesh, case / "constant" / "polyMesh")

    # loads: p = P on the source sphere, 0 on the far sphere; u from the face flux on both
    rbc = RbcCase(case)
    p_file, u_file = rbc.dictionary("0/p"), rbc.dictionary("0/U")
    p_file["boundaryField", "inlet"] = {"type": "fixedValue", "value": float(pressure)}
    p_file["boundaryField", "outlet"] = {"type": "fixedValue", "value": 0.0}
    for patch in ("inlet", "outlet"):
        u_file["boundaryField", patch] = {"type": "pressureInletVelocity", "value": [0.0, 0.0, 0.0]}
    with open(case / "constant" / "membraneProperties", "a") as f:
        f.write("\n// inflation test: the source and far spheres stay where they are\n"
                "meshMotion { fixedPatches (inlet outlet); }\n")
    transport = rbc.dictionary("constant/transportProperties")
    for zone in ("plasma", "cytosol", "membrane"):
        transport["zones", zone, "mu"] = float(mu[zone])
    control = rbc.control_dict
    for key, value in (("writeControl", "timeStep"), ("writeInterval", 1), ("purgeWrite", 2),
                       ("growBelowIterations", 30)):
        control[key] = value
    residual = tolerance if residual_tolerance is None else residual_tolerance
    # the shell's enclosed volume must change
    rbc.set_rbc_controls({"conserveVolume": False, "nOuterCorrectors": 40, "outerTolerance": float(tolerance),
                          "residualTolerance": float(residual), "velocityScale": float(f"{velocity_scale:.6g}")})
    # The plain outer iteration: judged by the velocity change alone (the residuals have a floor
    # here), the Anderson-accelerated one lets the shell's rigid translation, a mode nothing
    # elastic holds, wander: at 30 % its centre moved 18.6 nm in 30 ms against 0.03 nm (the
    # radius itself was as good, 0.25 % against 0.37 % from exact)
    rbc.set_rbc_controls({"elasticViscosityFactor": float(elastic_viscosity_factor), "andersonDepth": 0})

    return ShellCase(case=case, pressure_Pa=float(pressure), exact_outer_radius_m=exact, layers=layers,
                     angular_cells=mesh.info["structured"][1], n_cells=summary["n_cells"],
                     shear_modulus_Pa=shear_modulus, yeoh_C_Pa=yeoh_c, area_modulus_Pa=area_modulus,
                     viscosity_Pa_s=max(mu.values()),
                     source_radius_m=source_radius, info={"mesh": summary})


# -- measuring ----------------------------------------------------------------------


@dataclass
class ShellShape:
    """The deformed shell, from the mesh points of its two surfaces."""

    time: str
    outer_mean_m: float
    outer_min_m: float
    outer_max_m: float
    inner_mean_m: float
    centre_x_m: float

    @property
    def sphericity_deviation(self) -> float:
        """(max − min)/mean of the outer surface points' distance from the centre."""
        return (self.outer_max_m - self.outer_min_m) / self.outer_mean_m


def _interface_points(mesh, zone_a: str, zone_b: str) -> np.ndarray:
    from foamrbc.mesh.measure import faces_between

    offsets = np.concatenate([[0], np.cumsum(mesh.face_sizes)])
    faces = faces_between(mesh, zone_a, zone_b)
    return np.unique(np.concatenate([mesh.face_points[offsets[f]:offsets[f + 1]] for f in faces]))


def time_directories(case) -> list[Path]:
    return [d for _, d in RbcCase(case).times() if (d / "U").is_file()]


def measure_shell(case, time: str | None = None) -> ShellShape:
    """Outer and inner radii of the shell at ``time`` (default: the latest written time)."""
    from foamrbc.mesh.measure import read_points, read_polymesh

    case = Path(case)
    mesh = read_polymesh(case / "constant" / "polyMesh")
    if time is None:
        time = time_directories(case)[-1].name
    moved = case / time / "polyMesh" / "points"
    if moved.is_file():
        points = read_points(moved)
    elif float(time) == 0:
        points = mesh.points
    else:
        raise FileNotFoundError(f"{moved}: no mesh written at time {time}")
    outer = _interface_points(mesh, "membrane_0", "plasma")
    inner = _interface_points(mesh, "membrane_0", "cytosol_0")
    # centre: the mean axial position of the two axis points of the outer surface
    on_axis = outer[np.hypot(points[outer, 1], points[outer, 2]) == 0]
    centre_x = float(points[on_axis, 0].mean()) if len(on_axis) else 0.0
    centre = np.array([centre_x, 0.0, 0.0])
    d_out = np.linalg.norm(points[outer] - centre, axis=1)
    d_in = np.linalg.norm(points[inner] - centre, axis=1)
    return ShellShape(time=time, outer_mean_m=float(d_out.mean()), outer_min_m=float(d_out.min()),
                      outer_max_m=float(d_out.max()), inner_mean_m=float(d_in.mean()), centre_x_m=centre_x)


def read_steps(case) -> list[dict]:
    """rbcFoam's per-step record (postProcessing/rbcFoam/steps.csv) as floats."""
    return RbcCase(case).steps()


def run_shell_case(shell: ShellCase, env=None) -> dict:
    """Run rbcFoam on a made shell case; return the measured state against the exact one.

    Keys: ``state`` (rbcFoam's end state: finished, remesh, diverged), ``time_s`` (the last
    written time), ``shape`` (:class:`ShellShape`), ``relative_error`` (b − b_exact)/b_exact,
    ``displacement_error`` (b − b_exact)/(b_exact − B), ``drift`` (relative change of the
    equatorial radius over the last fifth of the run: how far from steady it still is),
    ``membrane_volume_change`` (relative, from the mesh), ``retries`` (steps retried with half
    the step), ``steps``, ``wall_s``.
    """
    import time

    from foamrbc.foam import run_program
    from foamrbc.foam.build import built_env
    from foamrbc.mesh.measure import read_points, read_polymesh, zone_volumes

    started = time.perf_counter()
    run_program("rbcFoam", shell.case, env=env or built_env(), check=False)
    wall = time.perf_counter() - started
    status = RbcCase(shell.case).status()
    if status is None:
        raise RuntimeError(f"rbcFoam wrote no status; see {shell.case / 'log.rbcFoam'}")
    shape = measure_shell(shell.case)
    steps = read_steps(shell.case)
    exact = shell.exact_outer_radius_m

    # equatorial radius (D/2 of the per-step record) a fifth of the run before the end
    t_end = steps[-1]["time_s"] if steps else 0.0
    radius = [(s["time_s"], 0.5 * s["diameter_m_0"]) for s in steps]
    earlier = [r for t, r in radius if t <= 0.8 * t_end]
    drift = (radius[-1][1] - earlier[-1]) / radius[-1][1] if earlier else float("nan")

    mesh = read_polymesh(shell.case / "constant" / "polyMesh")
    v0 = zone_volumes(mesh)["membrane_0"]
    mesh.points = read_points(shell.case / shape.time / "polyMesh" / "points")
    volume_change = zone_volumes(mesh)["membrane_0"] / v0 - 1

    log = (shell.case / "log.rbcFoam").read_text(errors="replace")
    return {
        "state": status.state,
        "reason": status.reason,
        "time_s": float(shape.time),
        "shape": shape,
        "steps": steps,
        "relative_error": (shape.outer_mean_m - exact) / exact,
        "displacement_error": (shape.outer_mean_m - exact) / (exact - shell.outer_radius_m),
        "drift": drift,
        "membrane_volume_change": volume_change,
        "retries": log.count("retrying with deltaT"),
        "wall_s": wall,
    }
