"""A red cell enters a tube narrower than itself through the scene's entrance (capillary.entrance_radius_um).

The smoke cell (radius 2 um) cannot be laid into a 1.7 um tube: the scene is refused, naming the
key that gives it an entrance. With a 3 um inlet and a 10 um taper it starts in the inlet, is
carried into the tube and elongates there, as red cells enter the glass capillaries of Hochmuth
et al. 1970 and Tomaiuolo et al. 2009. Independent checks of the cell in the tube: it stays inside
the wall (its diameter below the tube's), and it is at least as long as the shortest body of its
volume that fits the tube, a cylinder of the tube's radius, L >= V / (pi R^2).
"""

from __future__ import annotations

import math
import shutil

import numpy as np
import pytest

from foamrbc.case import make_case
from foamrbc.case.rbc_case import RbcCase
from foamrbc.cli import main as cli
from foamrbc.errors import SceneError
from foamrbc.foam import build
from foamrbc.scene import load_scene, resolve
from foamrbc.scene.layout import capillary_profile

pytestmark = [pytest.mark.openfoam, pytest.mark.build,
              pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")]

UM = 1e-6
TUBE_RADIUS_UM = 1.7


def narrow_tube(entrance: bool, area_modulus: float = 0.0) -> dict:
    raw = load_scene("smoke")
    base_dir = raw.pop("_base_dir", None)
    raw["capillary"].update({"radius_um": TUBE_RADIUS_UM, "start_um": -20, "end_um": 40})
    if entrance:
        raw["capillary"].update({"entrance_radius_um": 3.0, "transition_um": 10})
    # 0.5 mm/s mean in the tube; the steps of the smoke case's transit
    raw["flow"].update({"mean_velocity_m_s": 5e-4, "reference_diameter_um": 2 * TUBE_RADIUS_UM})
    raw["time"].update({"end_s": 0.2, "dt_s": 1e-4, "max_dt_s": 5e-4, "write_interval_s": 0.2})
    raw.setdefault("membrane", {})["area_modulus_Pa"] = area_modulus
    return resolve(raw, base_dir=base_dir)


@pytest.fixture(scope="module")
def entered(tmp_path_factory):
    """The entrance run of the scene above, by area modulus, made and run once for the tests below."""
    runs = {}

    def get(area_modulus=0.0):
        if area_modulus not in runs:
            build(progress=lambda *_: None)
            scene = narrow_tube(entrance=True, area_modulus=area_modulus)
            case = tmp_path_factory.mktemp(f"narrow-K{area_modulus:g}") / "case"
            make_case(scene, case, progress=lambda *_: None)
            assert cli(["run", str(case)]) == 0
            runs[area_modulus] = (scene, RbcCase(case).steps())
        return runs[area_modulus]

    return get


def test_a_tube_narrower_than_the_cell_needs_an_entrance():
    with pytest.raises(SceneError, match="capillary.entrance_radius_um"):
        narrow_tube(entrance=False)


def test_the_cell_enters_the_narrow_tube_and_elongates(entered):
    scene, rows = entered()
    profile = capillary_profile(scene)
    taper_end = max(b for _, b in profile.varying_intervals(-1.0, 1.0))
    x = np.array([r["centroid_x_m_0"] for r in rows])
    length = np.array([r["length_m_0"] for r in rows])
    diameter = np.array([r["diameter_m_0"] for r in rows])
    volume = np.array([r["volume_m3_0"] for r in rows])
    # the camera ended the run at the capillary's end, with the cell well inside the tube
    inside = x - length / 2 > taper_end
    assert inside[-1] and inside.sum() >= 10
    tube = TUBE_RADIUS_UM * UM
    assert diameter[inside].max() < 2 * tube
    assert np.all(length[inside] >= volume[inside] / (math.pi * tube**2))
    # it entered as a disc (L/D 0.33 at rest) and travels as a slug longer than it is wide (measured
    # L/D 1.16 at the end, against 0.35 still in the 3 um inlet)
    assert rows[0]["aspect_ratio_0"] < 0.6 and rows[-1]["aspect_ratio_0"] > 1.0
    # the cytosol's volume is held by the membrane's projection however much the tube squeezes it
    assert np.abs(volume / volume[0] - 1).max() < 1e-6


def test_the_area_term_keeps_the_squeezed_cells_area(entered):
    """The seed's solid gains area by thinning as the tube squeezes it; the membrane's area term
    (K = 30 G0, docs/validation/area-keeping.md) resists that. By the linear estimate the area
    strain goes as the tension over K_a plus the ~3 mu0 the shear modulus gives the solid, so 30 G0
    should cut it ~11x at the same tension; the shape, and so the tension, differ between the two
    runs, so the test asks for a 4x cut. Measured: at most 6.4 % without the term, 1.1 % with it
    (5.8x)."""
    _, plain = entered()
    scene, kept = entered(30 * 56.5)
    assert scene["membrane"]["area_modulus_Pa"] == pytest.approx(1695.0)

    def area_change(rows):
        area = np.array([r["area_m2_0"] for r in rows])
        return np.abs(area / area[0] - 1).max()

    assert area_change(plain) > 0.04
    assert area_change(kept) < area_change(plain) / 4
    # the cell still ends in the tube as a slug (measured L/D 1.06, 1.16 without the term), and
    # the cytosol's volume is held as before
    assert kept[-1]["aspect_ratio_0"] > 1.0
    volume = np.array([r["volume_m3_0"] for r in kept])
    assert np.abs(volume / volume[0] - 1).max() < 1e-6
