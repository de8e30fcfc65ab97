"""The species of an rbcFoam case carried onto a new mesh, conserving O2 and heme (a remesh).

What must survive a remesh is the amount of each species in each red cell's zones: the O2 of each
red cell (dissolved in its membrane and cytosol, and bound to its hemoglobin) and its heme. The
plasma is not conserved but mapped: a camera remesh refits the window to the cells, so the new
window's plasma can reach beyond the old one (there it takes the nearest old value, the
zero-gradient of the window's ends) or stop short of it, and its content changes with its volume.
Scaling the plasma to its old content instead, as this module first did, lowered its PO2 by 2.4 %
at oxygen-7.5's first remesh (the window grew) and the cells then unloaded into it; in
oxygen-6.5's throat the factor reached 13 %. Each field is mapped by overlap (the volume-weighted mean of the old
cells of the same zone that a new cell overlaps, :mod:`foamrbc.mesh.overlap`): this conserves
every old cell's content wherever the old and new zones cover the same region, keeps a
uniform state (an equilibrium) exactly as it was and makes no value outside the old ones' range
(no negative concentration). The zones' outlines are the same on both meshes up to the wall's
polyline and, when the mesher needed them resampled, the membranes' nodes, so the overlap leaves
a small mismatch; each field is then multiplied, per red cell's zone, by the positive factor that
makes its integral ∫ c dV (the wedge cell volumes of each mesh) equal the old one. Every species is
conserved per red cell's zone, hence so are each cell's total O2 (free + bound, any linear
combination) and heme; the plasma's change of O2 content is reported, for the run's O2 balance.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.spatial import cKDTree

from ..errors import FoamrbcError
from ..mesh.measure import PolyMesh, cell_volumes
from ..mesh.overlap import first_moment, meridian_polygons, shared_moments
from ..case.species import mechanism_for

#: rbcFoam's dissolved O2 field [mol/m3] (redCellSpecies); the hemoglobin fields are named after
#: the mechanism's species
DISSOLVED_O2 = "a"


def species_fields(scene: dict) -> list[str]:
    """The fields rbcFoam keeps the species in: dissolved O2, and the hemoglobin species unless the
    chemistry is ``none``."""
    if scene["physics"]["chemistry"] == "none":
        return [DISSOLVED_O2]
    return [DISSOLVED_O2, *(s.name for s in mechanism_for(scene).hemoglobin_species)]


def zone_of_cells(mesh: PolyMesh, zones: list[str]) -> np.ndarray:
    """Index into ``zones`` of every cell's cellZone."""
    label = np.full(mesh.n_cells, -1)
    for z, name in enumerate(zones):
        label[mesh.cell_zones[name]] = z
    if (label < 0).any():
        raise FoamrbcError(f"{int((label < 0).sum())} cells of the mesh are in none of the zones {zones}")
    return label


@dataclass(frozen=True)
class SpeciesRemap:
    values: dict[str, np.ndarray]  # field name -> new cell values
    max_rescale: float  # largest |factor - 1| of the per-zone correction: how far overlap alone was off
    uncovered_cells: int  # new cells overlapping no old cell of their zone (given the nearest one's value)
    content_change: float = 0.0  # new - old O2 (free + bound, by o2_weights) [mol per wedge]: the plasma's change


def _overlap_means(shared, covered: np.ndarray, old: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.asarray(shared @ old) / covered


def _nearest_in_zone(old_centres, new_centres, old_zone, new_zone, cells: np.ndarray) -> np.ndarray:
    """For the new ``cells``, the old cell of the same zone with the nearest centre."""
    source = np.empty(len(cells), dtype=np.int64)
    for z in np.unique(new_zone[cells]):
        pick = new_zone[cells] == z
        candidates = np.flatnonzero(old_zone == z)
        source[pick] = candidates[cKDTree(old_centres[candidates]).query(new_centres[cells[pick]])[1]]
    return source


def conserving_factors(old: np.ndarray, new: np.ndarray, vol_old: np.ndarray, vol_new: np.ndarray,
                       old_zone: np.ndarray, new_zone: np.ndarray, n_zones: int) -> np.ndarray:
    """Per zone, the factor that makes ∫ new dV equal ∫ old dV (1 where the zone holds none)."""
    content_old = np.bincount(old_zone, old * vol_old, minlength=n_zones)
    content_new = np.bincount(new_zone, new * vol_new, minlength=n_zones)
    lost = (content_new == 0) & (content_old != 0)
    if lost.any():
        raise FoamrbcError(f"remapping the species left zones {np.flatnonzero(lost).tolist()} empty that held "
                           "some: the new mesh does not overlap the old one there")
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(content_new != 0, content_old / content_new, 1.0)


#: the zone whose species are mapped, not conserved (see the module doc)
PLASMA = "plasma"


def remap_species(old_mesh: PolyMesh, old_points: np.ndarray, new_mesh: PolyMesh,
                  old_values: dict[str, np.ndarray], o2_weights: dict[str, float] | None = None) -> SpeciesRemap:
    """The species fields ``old_values`` (cell values on ``old_mesh`` at ``old_points``) on
    ``new_mesh``, each conserved to round-off in every zone but the plasma.

    ``o2_weights``: mol of O2 per mol of each field (1 for dissolved O2, the bound count for a
    hemoglobin species), for the change of O2 content the remap makes (the plasma's)."""
    zones = sorted(old_mesh.cell_zones)
    if sorted(new_mesh.cell_zones) != zones:
        raise FoamrbcError(f"the new mesh's zones {sorted(new_mesh.cell_zones)} are not the old mesh's {zones}")
    moved = replace(old_mesh, points=old_points)
    old_zone, new_zone = zone_of_cells(moved, zones), zone_of_cells(new_mesh, zones)
    old_polygons = meridian_polygons(moved, old_points)
    new_polygons = meridian_polygons(new_mesh, new_mesh.points)
    shared = shared_moments(old_polygons, new_polygons, old_zone, new_zone)
    covered = np.asarray(shared.sum(axis=1)).ravel()
    own = np.array([first_moment(p) for p in new_polygons])
    # a new cell sharing less than round-off with the old cells of its zone (where the new zone
    # reaches beyond the old one) takes the value of the nearest of them instead
    uncovered = np.flatnonzero(covered <= 1e-9 * own)
    source = _nearest_in_zone(np.array([p.mean(0) for p in old_polygons]),
                              np.array([p.mean(0) for p in new_polygons]), old_zone, new_zone, uncovered)
    vol_old, vol_new = cell_volumes(moved), cell_volumes(new_mesh)
    mapped_only = np.array([z == PLASMA for z in zones])
    values, rescale, change = {}, 0.0, 0.0
    for name, old in old_values.items():
        new = _overlap_means(shared, covered, old)
        new[uncovered] = old[source]
        factors = conserving_factors(old, new, vol_old, vol_new, old_zone, new_zone, len(zones))
        factors[mapped_only] = 1.0
        rescale = max(rescale, float(np.abs(factors - 1).max()))
        values[name] = new * factors[new_zone]
        weight = (o2_weights or {}).get(name, 0.0)
        change += weight * (float(values[name] @ vol_new) - float(old @ vol_old))
    return SpeciesRemap(values, rescale, len(uncovered), change)
