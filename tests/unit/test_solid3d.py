"""The 3D quasi-static membrane solid: derivatives, the enclosed volume, the exact inflated thick shell."""

import numpy as np
import pytest
import scipy.sparse as sp

from foamrbc.solid.enclosed_volume import EnclosedVolume
from foamrbc.solid.hexahedra import HexSolid, ThreadedSolid
from foamrbc.solid.laws import YeohLaw
from foamrbc.verification.shell import OUTER_RADIUS, inflation_pressure
from foamrbc.verification.shell3d import inflate_shell_3d, shell_mesh_3d

UM = 1e-6
G0, C = 56.5, 56.5 / 30


def shell(size_um, layers, order=1):
    """The verification shell A = 1.0 .. B = 1.5 um in 3D, with its points in micrometres."""
    mesh = shell_mesh_3d(size_um, layers, order=order)
    return mesh, mesh.points / UM


@pytest.mark.parametrize("order", [1, 2])
def test_forces_and_tangent_are_the_energy_derivatives(order):
    mesh, X = shell(0.8, 2 if order == 1 else 1, order)
    rng = np.random.default_rng(1)
    x = 1.1 * X + (0.05 if order == 1 else 0.01) * rng.standard_normal(X.shape)  # large and uneven
    solid, law = HexSolid(X, mesh.hexes), YeohLaw(G0, 5.0)
    multipliers = rng.standard_normal((len(mesh.hexes), solid.pressure_dofs))
    e, f, (rows, cols, vals), _ = solid.evaluate(x, law, 100.0, multipliers)
    K = sp.csr_matrix((vals, (rows, cols)), shape=(solid.n_dofs,) * 2)
    d, eps = rng.standard_normal(x.shape), 1e-6
    ep, fp, _, _ = solid.evaluate(x + eps * d, law, 100.0, multipliers, tangent=False)
    em, fm, _, _ = solid.evaluate(x - eps * d, law, 100.0, multipliers, tangent=False)
    # central differences: truncation ~ eps^2, round-off ~ 1e-16 / eps
    assert (ep - em) / (2 * eps) == pytest.approx(f @ d.ravel(), rel=1e-7)
    kd = K @ d.ravel()
    assert np.linalg.norm((fp - fm) / (2 * eps) - kd) < 1e-6 * np.linalg.norm(kd)
    assert abs(K - K.T).max() < 1e-12 * abs(K).max()


def test_threaded_assembly_equals_the_serial_one():
    """--np: the element blocks on threads sum to the same energy, forces and tangent (round-off only)."""
    mesh, X = shell(0.8, 2)
    rng = np.random.default_rng(2)
    x = 1.1 * X + 0.05 * rng.standard_normal(X.shape)
    solid, law = HexSolid(X, mesh.hexes), YeohLaw(G0, 5.0)
    multipliers = rng.standard_normal((len(mesh.hexes), 1))
    threaded = ThreadedSolid(solid, 3)
    e, f, (rows, cols, vals), _ = solid.evaluate(x, law, 100.0, multipliers)
    et, ft, (rt, ct, vt), _ = threaded.evaluate(x, law, 100.0, multipliers)
    n = (solid.n_dofs,) * 2
    K, Kt = sp.csr_matrix((vals, (rows, cols)), shape=n), sp.csr_matrix((vt, (rt, ct)), shape=n)
    assert et == pytest.approx(e, rel=1e-13)
    assert np.abs(ft - f).max() < 1e-13 * np.abs(f).max()
    assert abs(Kt - K).max() < 1e-13 * abs(K).max()
    assert np.array_equal(threaded.element_volume_ratio(x), solid.element_volume_ratio(x))
    assert np.array_equal(threaded.volume_moments(x), solid.volume_moments(x))


def test_enclosed_volume_derivatives_and_convergence():
    mesh, X = shell(0.8, 2)
    cav = EnclosedVolume(mesh.inner_quads, len(X))
    rng = np.random.default_rng(2)
    x = X + 0.05 * rng.standard_normal(X.shape)
    d, eps = rng.standard_normal(x.shape), 1e-6
    g = cav.gradient(x)
    assert (cav.value(x + eps * d) - cav.value(x - eps * d)) / (2 * eps) == pytest.approx(g @ d.ravel(), rel=1e-7)
    rows, cols, vals = cav.hessian(x)
    H = sp.csr_matrix((vals, (rows, cols)), shape=(cav.n_dofs,) * 2)
    hd = H @ d.ravel()
    assert np.linalg.norm((cav.gradient(x + eps * d) - cav.gradient(x - eps * d)) / (2 * eps) - hd) \
        < 1e-6 * np.linalg.norm(hd)
    # the polyhedral cavity converges to the sphere's 4/3 pi A^3 at second order in the element size
    errors = []
    for size in (0.4, 0.2):
        m, Xs = shell(size, 2)
        errors.append(abs(EnclosedVolume(m.inner_quads, len(Xs)).value(Xs) / (4 / 3 * np.pi) - 1))
    assert errors[1] < errors[0] / 3.0


@pytest.mark.parametrize("stretch, order, size_um, layers", [(1.1, 1, 0.3, 4), (1.3, 1, 0.3, 4),
                                                             (1.1, 2, 0.8, 1), (1.3, 2, 0.8, 1)])
def test_inflated_thick_yeoh_shell_matches_the_exact_pressure(stretch, order, size_um, layers):
    """Volume-controlled inflation to b/B; the cavity's multiplier is the pressure of the exact radial solution.

    Tolerance 1 %: the issue's. Measured: 8-node, 0.3 um, 4 layers: +0.63 % and +0.02 %; 27-node,
    0.8 um, one layer across the 0.5 um wall: -0.20 % and +0.51 %. The outer radius: within 0.1 %
    on the 8-node mesh; -0.19 % and -0.14 % on the 27-node one, whose cavity is measured on the
    polyhedron of its faces' quarters (0.4 um facets on a 1 um sphere), not on the curved faces.
    """
    r = inflate_shell_3d(stretch, shear_modulus=G0, yeoh_c=C, size_um=size_um, layers=layers, order=order)
    exact = inflation_pressure(stretch * OUTER_RADIUS, shear_modulus=G0, yeoh_c=C)
    assert r.pressure_Pa == pytest.approx(exact, rel=1e-2)
    assert r.outer_radius_um == pytest.approx(stretch * OUTER_RADIUS / UM, rel=1e-3 if order == 1 else 3e-3)
    assert abs(r.cavity_volume_error) < 1e-9
    assert r.max_element_volume_error < 1e-6


def test_3d_solver_refuses_the_area_term_naming_the_key():
    from foamrbc.solid.laws import law_from_membrane

    membrane = {"law": "yeoh", "shear_modulus_Pa": 56.5, "yeoh_C_Pa": 1.883, "area_modulus_Pa": 565.0}
    with pytest.raises(ValueError, match="membrane.area_modulus_Pa = 565.0"):
        law_from_membrane(membrane)
    assert law_from_membrane({**membrane, "area_modulus_Pa": 0.0}).shear_modulus == 56.5
