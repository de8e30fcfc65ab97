"""rbcFoam species (issue 6, lab frame): O2 and hemoglobin against exact and independent answers.

Numbers measured when these were written (small meshes; see docs/validation/oxygen.md):

- diffusion into a resting layered sphere (cytosol 0.3-1.0 um, membrane to 1.2 um with D/10,
  plasma to 3 um, Robin far sphere), cytosol-mean (a - a_inf)/(a0 - a_inf) against the series over
  4 ms, max error: 4 layers x 16 angles, dt 40/20/10 us: 9.0e-3 / 5.9e-3 / 4.7e-3 (then limited
  by the mesh); 8 layers x 32, dt 10/5 us: 2.9e-3 / 2.1e-3;
- 0D limit (D = 1e-5 m^2/s everywhere, closed, dissolved O2 at 100 mmHg over Hb at equilibrium
  with 40): SO2 against SciPy's closed-volume transient, max error at dt 40/20/10/2 us:
  1.45e-3 / 6.7e-4 / 3.3e-4 / 6.2e-5 — the first-order splitting error of transport-then-react;
- equilibrium against kinetic chemistry on the sphere uptake (20 ms): max |dSO2| 9.2e-3 with
  the mechanism's rates, 3.1e-4 with every rate x 10 (same equilibrium).
"""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest

from foamrbc.case import make_case
from foamrbc.chemistry import load_mechanism
from foamrbc.chemistry.mwc_equilibrium import equilibrium_hemoglobin_molm3
from foamrbc.chemistry.scipy_model import MassActionModel, integrate
from foamrbc.foam.fields import read_internal_field
from foamrbc.mesh.measure import cell_volumes, faces_between, read_points, read_polymesh
from foamrbc.scene import load_scene, resolve
from foamrbc.case.species import mechanism_for
from foamrbc.case.rbc_case import RbcCase
from foamrbc.verification.oxygen import (
    LayeredSphere,
    make_diffusion_sphere_case,
    read_steps,
    scale_rate_constants,
)

UM = 1e-6


def _fv_reference(sphere: LayeredSphere, t: np.ndarray, r_hi: float, cells_per_um: int) -> np.ndarray:
    """Independent answer: finite volumes in r (series half-cell resistances), BDF in time."""
    from scipy.integrate import solve_ivp

    edges = [np.linspace(ra, rb, max(4, round((rb - ra) / UM * cells_per_um)) + 1)[:-1]
             for ra, rb in zip(sphere.radii[:-1], sphere.radii[1:])]
    edges = np.concatenate(edges + [[sphere.radii[-1]]])
    rc, vol = 0.5 * (edges[1:] + edges[:-1]), (edges[1:] ** 3 - edges[:-1] ** 3) / 3
    d = np.empty_like(rc)
    for i, (ra, rb) in enumerate(zip(sphere.radii[:-1], sphere.radii[1:])):
        d[(rc > ra) & (rc < rb)] = sphere.diffusivities[i]
    area = edges**2
    g = area[1:-1] / ((edges[1:-1] - rc[:-1]) / d[:-1] + (rc[1:] - edges[1:-1]) / d[1:])
    g_far = area[-1] / (1 / sphere.transfer + (edges[-1] - rc[-1]) / d[-1])

    def rhs(_, th):
        flux = np.zeros(len(edges))
        flux[1:-1] = -g * (th[1:] - th[:-1])
        flux[-1] = g_far * th[-1]
        return -(flux[1:] - flux[:-1]) / vol

    sol = solve_ivp(rhs, (0, t[-1]), np.ones(len(rc)), method="BDF", t_eval=t, rtol=1e-10, atol=1e-13)
    sel = rc < r_hi
    return (sol.y[sel] * vol[sel, None]).sum(0) / vol[sel].sum()


SPHERE = LayeredSphere((0.3 * UM, 1.0 * UM, 1.2 * UM, 3.0 * UM), (1e-9, 1e-10, 2.4e-9), 1e-9 / 0.6e-6)


def test_layered_sphere_series_against_finite_volumes():
    """The series solution itself, against a method-of-lines solution converging as h^2."""
    t = np.array([1e-4, 5e-4, 1e-3, 2e-3, 4e-3])
    series = SPHERE.mean_excess(t, 0.3 * UM, 1.0 * UM)
    coarse = np.abs(_fv_reference(SPHERE, t, 1.0 * UM, 100) - series).max()
    fine = np.abs(_fv_reference(SPHERE, t, 1.0 * UM, 400) - series).max()
    # measured 9.8e-6 and 6.1e-7: second order (16x for 4x cells) towards the series
    assert fine < 2e-6
    assert coarse / fine > 8
    assert series[0] > 0.99 and series[-1] < 0.1  # the interval covers the uptake


def _run(case):
    from foamrbc.foam import build
    from foamrbc.foam.build import built_env

    build(progress=lambda *_: None)
    proc = subprocess.run(["rbcFoam", "-case", str(case)], env=built_env(), capture_output=True, text=True)
    (case / "log.rbcFoam").write_text(proc.stdout + proc.stderr)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return read_steps(case)


def _sphere_error(tmp_path, name, dt, layers, angles):
    c = make_diffusion_sphere_case(tmp_path / name, dt_s=dt, end_s=4e-3, layers=layers, angular_cells=angles,
                                   write_every=10**6, d_membrane=1e-10, chemistry="none")
    assert c.sphere == SPHERE
    s = _run(c.case)
    frac = (s["po2_Pa_0"] - c.far_PO2_Pa) / (c.initial_PO2_Pa - c.far_PO2_Pa)
    exact = c.sphere.mean_excess(s["time_s"], c.sphere.radii[0], c.sphere.radii[1])
    return np.abs(frac - exact).max(), s


def test_diffusion_into_resting_sphere_with_membrane_resistance(tmp_path):
    """Pure O2 diffusion (no Hb) through a membrane ten times less diffusive, against the series.

    Tolerances from the convergence study in the module docstring: the error falls with dt and
    h (9.0e-3 coarse, 2.9e-3 refined in both); the test checks both levels and that refining
    cuts the error by more than 2.
    """
    coarse, steps = _sphere_error(tmp_path, "coarse", 4e-5, 4, 16)
    fine, _ = _sphere_error(tmp_path, "fine", 1e-5, 8, 32)
    assert coarse < 1.2e-2
    assert fine < 4e-3
    assert coarse / fine > 2
    # nothing enters but through the far sphere: the balance closes to the linear solver
    assert np.abs(steps["o2_balance_step"]).max() < 1e-10
    assert np.abs(steps["o2_balance_run"]).max() < 1e-9


def test_smoke_with_species_runs_and_balances_o2(tmp_path):
    """The smoke scene with species on (flow, moving mesh, kinetics, wall flux on the whole
    window): a few steps, the O2 balance residual below 1e-6 of the content every step."""
    scene = load_scene("smoke")
    scene["physics"]["species"] = True
    scene["oxygen"]["permeable_start_um"] = -20.0
    scene["oxygen"]["permeable_end_um"] = 20.0
    scene["time"]["end_s"] = 4e-4
    case = tmp_path / "smoke-o2"
    make_case(scene, case, progress=lambda *_: None)
    s = _run(case)
    assert len(s["time_s"]) >= 4
    assert np.abs(s["o2_balance_step"]).max() < 1e-6
    assert np.abs(s["o2_balance_run"]).max() < 1e-6
    # O2 enters through the wall and the cell takes some up; the cell moves with the flow
    assert (s["o2_wall_inflow_mol_s"] > 0).all()
    assert (s["o2_membrane_flux_mol_s_0"] > 0).all()
    assert np.all(np.diff(s["so2_0"]) > 0)
    assert abs(s["centroid_x_m_0"][-1] - s["centroid_x_m_0"][0]) > 0
    # starting state: PO2 40 mmHg, Hb at equilibrium with it (SO2 ~ 0.75, docs/reference/parameters.md)
    assert 0.74 < s["so2_0"][0] < 0.76
    assert abs(s["po2_Pa_0"][0] / 133.322387415 - 40) < 0.5


def test_uniform_species_stay_uniform_on_the_moving_mesh(tmp_path):
    """Smoke scene, wall impermeable, Hb at equilibrium with the uniform PO2: the exact answer is
    uniform O2 and hemoglobin at every time, while the flow moves and deforms the cell. The
    membrane-cytosol faces do not move with the fluid flux (interpolated point velocities, volume
    projection, dilation: the cells along the membrane change volume by up to 2.5 % per step
    here), so Hb, which sees no flux through them, must attribute that volume change to the mesh.

    Measured after 4 steps: tetramer spread 3e-15 (old code: 0.27, 5.03..6.46 mol/m^3 next to
    the membrane), each species 8e-14, heme 3e-15, O2 1.2e-11 (the pressure solver's div(phi)
    residual, ~7e-12 of a cell volume per step, accumulates in the conservative O2 equation).
    Tolerances: far above these, far below any real drift; the linear solver stops at 1e-13."""
    raw = load_scene("smoke")
    base_dir = raw.pop("_base_dir", None)
    step = 1e-4
    raw["physics"] = {"species": True}
    raw["oxygen"] = {"permeable_start_um": 500.0, "permeable_end_um": 600.0}  # beyond the window
    raw["time"].update({"end_s": 4 * step, "dt_s": step, "max_dt_s": step, "adaptive": False,
                        "write_interval_s": 4 * step})
    scene = resolve(raw, base_dir=base_dir)
    case = tmp_path / "uniform"
    make_case(scene, case, progress=lambda *_: None)
    s = _run(case)
    # the per-cell Hb rescale conserves the O2 bound to Hb too (measured 1e-15)
    assert np.abs(s["o2_balance_run"]).max() < 1e-12

    mesh = read_polymesh(case / "constant" / "polyMesh")
    v0 = cell_volumes(mesh)
    last = [d for _, d in RbcCase(case).times() if (d / "H0_T").is_file()][-1]
    assert float(last.name) == pytest.approx(4 * step)
    mesh.points = read_points(last / "polyMesh" / "points")
    v = cell_volumes(mesh)
    hb = mechanism_for(scene).hemoglobin_species
    fields = {sp.name: read_internal_field(last / sp.name, n_cells=mesh.n_cells) for sp in hb}
    a = read_internal_field(last / "a", n_cells=mesh.n_cells)
    tetramer = sum(fields.values())
    cytosol = mesh.cell_zones["cytosol_0"]
    touching = faces_between(mesh, "membrane_0", "cytosol_0")
    edge = np.intersect1d(np.concatenate([mesh.owner[touching], mesh.neighbour[touching]]), cytosol)

    def spread(x):
        return (x.max() - x.min()) / x.mean()

    # the case does what it is for: the cells along the membrane changed volume
    assert np.abs(v[edge] / v0[edge] - 1).max() > 1e-2
    assert spread(tetramer[edge]) < 1e-10
    assert spread(tetramer[cytosol]) < 1e-10
    assert max(spread(f[cytosol]) for f in fields.values()) < 1e-10
    assert spread(a) < 1e-9
    # no Hb outside the cytosol; heme conserved (the tetramer of the initial state)
    outside = np.setdiff1d(np.arange(mesh.n_cells), cytosol)
    assert all((f[outside] == 0).all() for f in fields.values())
    tetramer0 = scene["oxygen"]["hemoglobin_tetramer_mM"]
    assert abs((tetramer * v)[cytosol].sum() / (tetramer0 * v0[cytosol].sum()) - 1) < 1e-12


def _zero_d(tmp_path, chemistry, dt, end, species_dt=None):
    c = make_diffusion_sphere_case(tmp_path / f"0d-{chemistry}-{dt:g}-{species_dt}", dt_s=dt, end_s=end,
                                   species_max_dt_s=species_dt or dt, layers=3, angular_cells=12,
                                   write_every=10**6, source_radius=0.2 * UM, inner_radius=2.5 * UM,
                                   outer_radius=2.7 * UM, far_radius=3.0 * UM, d_cytosol=1e-5, d_membrane=1e-5,
                                   d_plasma=1e-5, d_hemoglobin=1e-5, permeable=False, chemistry=chemistry,
                                   initial_po2_mmHg=100.0, hemoglobin_po2_mmHg=40.0)
    return c, _run(c.case)


def _closed_volume_reference(c, s):
    from foamrbc.mesh.measure import zone_volumes

    vol = zone_volumes(c.case / "constant" / "polyMesh")
    fraction = vol["cytosol_0"] / sum(vol.values())
    mech = load_mechanism()
    o2 = float(mech.o2_concentration_molm3(100.0))
    h0 = equilibrium_hemoglobin_molm3(mech, float(mech.o2_concentration_molm3(40.0)), 5.2 * fraction)
    # from t = 0, so that [0] is the start and [1:] the outputs
    return integrate(MassActionModel(mech), np.concatenate([[o2], h0]), np.concatenate([[0.0], s["time_s"]]),
                     method="Radau", rtol=1e-10, atol=1e-14)


@pytest.mark.parametrize("flow_dt", [2e-6, 4e-5])
def test_zero_d_limit_equals_closed_volume_transient(tmp_path, flow_dt):
    """Huge diffusivities, closed: the domain is one well-mixed volume whose hemoglobin sits in
    the cytosol fraction f of it — the closed-volume transient with tetramer 5.2 f mol/m^3
    (the network is linear in hemoglobin at given O2, so scaling h by f scales every rate
    alike). SO2 within 1e-4 with species steps of 2 us, because the splitting error is first
    order (module doc: 1.45e-3 with one species step per 40 us flow step): taken as the flow
    step itself, or as 20 sub-steps of a 40 us flow step (oxygen.max_dt_s), which must be as
    accurate."""
    c, s = _zero_d(tmp_path, "kinetic", flow_dt, 3e-4, species_dt=2e-6)
    # equal sub-steps of at most 2 us in every flow step (the last one lands on the end time)
    assert (s["species_substeps"] == np.ceil(s["dt_s"] / 2e-6 * (1 - 1e-9))).all()
    assert s["species_substeps"].max() == round(flow_dt / 2e-6) * (1.5 if flow_dt > 2e-6 else 1)
    ref = _closed_volume_reference(c, s)
    assert ref.so2[-1] - ref.so2[0] > 3e-3
    assert ref.so2[-1] - ref.so2[1] > 1e-3  # the outputs see the transient, not only its end
    assert np.abs(s["so2_0"] - ref.so2[1:]).max() < 1e-4
    assert np.abs(s["o2_balance_step"]).max() < 1e-9


def test_equilibrium_chemistry_is_the_fast_reaction_limit(tmp_path):
    """Uptake by the resting sphere with hemoglobin: kinetic chemistry with every rate x 10
    (same equilibrium) against the equilibrium option; with the mechanism's own rates they
    differ more (9.2e-3 at 20 ms on the finer run of the module doc), and the gap closes as the
    reactions speed up."""
    results = {}
    for name, chemistry, factor in (("eq", "equilibrium", 1), ("k1", "kinetic", 1), ("k10", "kinetic", 10)):
        c = make_diffusion_sphere_case(tmp_path / name, dt_s=2e-4, end_s=1e-2, layers=3, angular_cells=12,
                                       write_every=10**6, d_membrane=1e-9, chemistry=chemistry)
        if factor != 1:
            scale_rate_constants(c.case, factor)
        results[name] = _run(c.case)["so2_0"]
    rise = results["eq"][-1] - results["eq"][0]
    slow = np.abs(results["k1"] - results["eq"]).max()
    fast = np.abs(results["k10"] - results["eq"]).max()
    assert rise > 0.05
    assert fast < 1e-3
    assert fast < slow / 10
