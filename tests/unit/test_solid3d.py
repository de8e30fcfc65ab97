"""The 3D quasi-static membrane solid: derivatives, the enclosed volume, the exact inflated thick shell."""

import numpy as np
import pytest
import scipy.sparse as sp

from foamrbc.geometry.cells import RBCShape
from foamrbc.mesh.cell3d import cell_mesh_3d
from foamrbc.solid.constraints import CavityVolume
from foamrbc.solid.enclosed_volume import EnclosedVolume
from foamrbc.solid.hexahedra import HexSolid
from foamrbc.solid.laws import YeohLaw
from foamrbc.solid.quasistatic import MembraneProblem
from foamrbc.verification.shell import inflation_pressure

UM = 1e-6
G0, C = 56.5, 56.5 / 30


def shell(size_um, layers, inner_um=1.0, outer_um=1.5):
    """A thick spherical shell A..B as the Evans–Fung family's sphere (c0 = 2), in micrometres."""
    shape = RBCShape("sphere", diameter=2 * outer_um * UM, c0=2.0, c1=0.0, c2=0.0,
                     membrane_thickness=(outer_um - inner_um) * UM)
    mesh = cell_mesh_3d(shape, size_um * UM, layers=layers)
    return mesh, mesh.points / UM


def test_forces_and_tangent_are_the_energy_derivatives():
    mesh, X = shell(0.8, 2)
    rng = np.random.default_rng(1)
    x = 1.1 * X + 0.05 * rng.standard_normal(X.shape)  # a large, uneven deformation
    solid, law = HexSolid(X, mesh.hexes), YeohLaw(G0, 5.0)
    multipliers = rng.standard_normal(len(mesh.hexes))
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


@pytest.mark.parametrize("stretch", [1.1, 1.3])
def test_inflated_thick_yeoh_shell_matches_the_exact_pressure(stretch):
    """Volume-controlled inflation to b/B; the cavity's multiplier is the pressure of the exact radial solution.

    Tolerance 1 %: the issue's; on this mesh (0.3 um, 4 layers) the pressure is within 0.6 % at 1.1.
    """
    mesh, X = shell(0.3, 4)
    solid, law = HexSolid(X, mesh.hexes), YeohLaw(G0, C)
    cavity = EnclosedVolume(mesh.inner_quads, len(X))
    V0 = cavity.value(X)
    target = CavityVolume(cavity, V0, 100 * G0 / V0, 1e-10)
    # rigid motions: the poles keep x and y, one rim node keeps y and z (all consistent with a radial map)
    outer = X[: mesh.surface_nodes]
    top, bottom, rim = int(np.argmax(outer[:, 2])), int(np.argmin(outer[:, 2])), int(np.argmax(outer[:, 0]))
    problem = MembraneProblem(solid, law, [target],
                              held_components=[(top, 0), (top, 1), (bottom, 0), (bottom, 1), (rim, 1), (rim, 2)])
    b = 1.5 * stretch
    a3 = b**3 - 1.5**3 + 1.0  # incompressible: the cavity is A^3 -> a^3
    x = X.copy()
    for fraction in np.linspace(0, 1, 6)[1:]:
        target.target = V0 * (1 + fraction * (a3 - 1))
        eq = problem.solve(x, np.zeros(solid.n_dofs), force_tol=1e-8)
        x = eq.x
    pressure = -eq.multipliers[0]
    exact = inflation_pressure(b * UM, shear_modulus=G0, yeoh_c=C)
    assert pressure == pytest.approx(exact, rel=1e-2)
    assert np.linalg.norm(x[: mesh.surface_nodes], axis=1).mean() == pytest.approx(b, rel=1e-3)
    assert abs(cavity.value(x) / (V0 * a3) - 1) < 1e-9
    assert eq.max_element_volume_error < 1e-6
