"""Oxygen in a species run, from the fields rbcFoam wrote: SO₂, PO₂ and the O₂ flux in the plasma.

The definitions are rbcFoam's (``redCellSpecies::updateObservables``, docs/method/oxygen.md
"Species columns"), recomputed here from the species themselves so that the report does not
depend on the solver's derived ``SO2``/``PO2`` fields:

* SO₂ of a cytosol cell = Σᵢ nᵢ hᵢ / (s Σᵢ hᵢ), hᵢ the hemoglobin species, nᵢ the O₂ each binds
  and s the sites per tetramer (the most any species binds, 4), as in the seed;
* PO₂ = a/β, a the dissolved O₂ and β the mechanism's solubility (the one
  :mod:`foamrbc.case.species` gives the solver);
* the O₂ flux in the plasma, J = a (U − U_cell eₓ) − D_plasma ∇a: convection relative to the
  red cell the render is centred on, plus diffusion, with ∇a a least-squares gradient of the
  plasma cell values in the meridian plane.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..chemistry.mechanism import Mechanism
from ..foam.fields import read_internal_field
from ..mesh.measure import PolyMesh
from ..case.species import mechanism_for
from .case_mesh import front_faces, meridian_coordinates
from .reader import Results

#: rbcFoam's field of dissolved O₂ [mol/m³]
DISSOLVED_O2_FIELD = "a"


def hemoglobin_field_names(mech: Mechanism) -> list[str]:
    return [s.name for s in mech.hemoglobin_species]


def read_species_fields(time_dir: Path, mech: Mechanism, n_cells: int) -> dict[str, np.ndarray]:
    """Dissolved O₂ and every hemoglobin species [mol/m³] per mesh cell at one written time."""
    names = [DISSOLVED_O2_FIELD, *hemoglobin_field_names(mech)]
    missing = [n for n in names if not (time_dir / n).is_file()]
    if len(missing) == len(names):
        # rbcFoam makes the initial species itself and writes them from the first output time on
        raise FileNotFoundError(f"{time_dir}: no species fields written (the start of a run has none)")
    if missing:
        raise FileNotFoundError(f"{time_dir}: species fields {', '.join(missing)} missing (an incomplete write?)")
    return {name: read_internal_field(time_dir / name, n_cells=n_cells) for name in names}


def sites_per_tetramer(mech: Mechanism) -> int:
    """O₂ sites of a tetramer: the most O₂ any species binds (hemoglobinKinetics does the same)."""
    return max(s.bound_o2 for s in mech.hemoglobin_species)


def hemoglobin_saturation(fields: dict[str, np.ndarray], mech: Mechanism) -> np.ndarray:
    """SO₂ per mesh cell: bound O₂ over O₂ sites; NaN where there is no hemoglobin (plasma, membrane)."""
    hb = mech.hemoglobin_species
    sites = sites_per_tetramer(mech)
    bound = sum(s.bound_o2 * fields[s.name] for s in hb)
    tetramer = sum(fields[s.name] for s in hb)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(tetramer > 0, bound / (sites * tetramer), np.nan)


def partial_pressure_Pa(dissolved_o2_molm3: np.ndarray, mech: Mechanism) -> np.ndarray:
    """PO₂ [Pa] of dissolved O₂ (Henry's law with the mechanism's β, as rbcFoam)."""
    return dissolved_o2_molm3 / mech.beta_molm3_per_Pa


def middle_cell(results: Results) -> int:
    """The red cell in the middle of the train: the median of the first recorded centroids.

    By position, not by index, because nothing promises that cell k is the k-th along the
    capillary; with an even count the upstream one of the two middle cells.
    """
    first = results.cells["centroid_x_m"][0]
    order = np.argsort(first)
    return int(order[(len(order) - 1) // 2])


# -- the flux in the plasma ------------------------------------------------------------


def front_face_centres(mesh: PolyMesh) -> tuple[np.ndarray, np.ndarray]:
    """(owner cells, (x, r) area centroid of each cell's front face): every cell's position in the
    meridian plane, where the wedge's cells are polygons."""
    owners, polygons = front_faces(mesh)
    xr = meridian_coordinates(mesh.points)
    centres = np.empty((len(polygons), 2))
    for i, labels in enumerate(polygons):
        p = xr[labels]
        q = np.roll(p, -1, axis=0)
        cross = p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]
        area = cross.sum() / 2
        centres[i] = ((p + q) * cross[:, None]).sum(axis=0) / (6 * area)
    return owners, centres


def least_squares_gradient(values: np.ndarray, centres: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    """(∂/∂x, ∂/∂r) per cell from its neighbours across ``pairs`` (internal faces), weighted 1/|d|².

    ``values`` and ``centres`` are indexed by cell; cells with fewer than two independent
    neighbour directions (a corner) get NaN rather than a guess.
    """
    n = len(values)
    a, b = pairs[:, 0], pairs[:, 1]
    d = centres[b] - centres[a]
    dv = values[b] - values[a]
    w = 1.0 / np.einsum("ij,ij->i", d, d)
    outer = w[:, None, None] * d[:, :, None] * d[:, None, :]
    rhs = (w * dv)[:, None] * d
    # Each face counts for both of its cells, with the same d d^T and the same d dv
    matrix = np.zeros((n, 2, 2))
    vector = np.zeros((n, 2))
    for cell in (a, b):
        np.add.at(matrix, cell, outer)
        np.add.at(vector, cell, rhs)
    gradient = np.full((n, 2), np.nan)
    det = np.linalg.det(matrix)
    scale = np.einsum("nii->n", matrix) ** 2
    solvable = det > 1e-8 * scale
    gradient[solvable] = np.linalg.solve(matrix[solvable], vector[solvable][..., None])[..., 0]
    return gradient


def _internal_pairs_within(mesh: PolyMesh, cells: np.ndarray) -> np.ndarray:
    """(owner, neighbour) of the internal faces with both cells in ``cells``: the plasma's own
    neighbours, because ∇a jumps at the membrane where D does."""
    inside = np.zeros(mesh.n_cells, dtype=bool)
    inside[cells] = True
    owner = mesh.owner[: len(mesh.neighbour)]
    keep = inside[owner] & inside[mesh.neighbour]
    return np.column_stack([owner[keep], mesh.neighbour[keep]])


@dataclass
class PlasmaFlux:
    """The O₂ flux J [mol/(m² s)] at plasma cells, in the meridian plane."""

    position_xr_m: np.ndarray  # (n, 2)
    flux_xr: np.ndarray  # (n, 2) axial and radial components


def plasma_o2_flux(mesh: PolyMesh, dissolved_o2: np.ndarray, velocity: np.ndarray, d_plasma_m2_s: float,
                   frame_velocity_m_s: float) -> PlasmaFlux:
    """J = a (U − U_frame eₓ) − D ∇a at every plasma cell with a gradient.

    The cell centres lie on the wedge's mid-plane z = 0, where y is the radial direction, so
    U_r = U_y there.
    """
    owners, centres = front_face_centres(mesh)
    centre_of = np.full((mesh.n_cells, 2), np.nan)
    centre_of[owners] = centres
    plasma = np.asarray(mesh.cell_zones["plasma"])
    gradient = least_squares_gradient(dissolved_o2, centre_of, _internal_pairs_within(mesh, plasma))[plasma]
    relative = np.column_stack([velocity[plasma, 0] - frame_velocity_m_s, velocity[plasma, 1]])
    flux = dissolved_o2[plasma, None] * relative - d_plasma_m2_s * gradient
    ok = np.all(np.isfinite(flux), axis=1)
    return PlasmaFlux(centre_of[plasma][ok], flux[ok])


def plasma_diffusivity(results: Results) -> float:
    """D₁ [m²/s], the plasma's O₂ diffusivity the scene gave the solver (speciesProperties)."""
    return float(results.scene["oxygen"]["D_plasma_m2_s"])


def case_mechanism(results: Results) -> Mechanism:
    return mechanism_for(results.scene)
