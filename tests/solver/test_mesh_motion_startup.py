"""The fluid mesh through a red cell's start-up, where the old mesh motion folded, and the remesh
where its shape has settled.

capillary-1's seed cell turns from its biconcave rest shape into a parachute in its first ~50 ms.
With the displacement Laplacian's non-orthogonal correction lagged from step to step and its
diffusivity taken on the current mesh, the fluid mesh alternated between two states once its worst
faces reached ~60 degrees (non-orthogonality +5, -4, +6, -5 degrees on consecutive steps from
13 ms on) and folded at 20.7 ms (66 -> 78 degrees in one step): the run remeshed there
(docs/decisions/mesh-motion.md). The motion now converges the correction within the step on a
diffusivity from the reference mesh. The start-up then wears the mesh to ~61 degrees without
folding, and where the shape has settled (the flow would freeze) the run remeshes once, on purpose:
a worn mesh biases the settled L/D by up to 3.5 %.
"""

from __future__ import annotations

import csv
import shutil

import numpy as np
import pytest

from foamrbc.case import make_case
from foamrbc.case.rbc_case import RbcCase
from foamrbc.cli import main as cli
from foamrbc.foam import build
from foamrbc.scene import load_scene, resolve

pytestmark = [pytest.mark.openfoam, pytest.mark.build,
              pytest.mark.skipif(shutil.which("checkMesh") is None, reason="OpenFOAM not installed")]

#: Past the settled-shape remesh (measured at 0.123 s) and the first frozen step on the fresh
#: mesh (0.204 s)
END_S = 0.21
#: The old motion folded at 20.7 ms (with steps of at most 0.25 ms at 25.7 ms); the new one wears
#: smoothly through the start-up
START_UP_S = 0.03


def test_the_start_up_does_not_fold_the_mesh_and_the_settled_shape_gets_a_fresh_one(tmp_path):
    build(progress=lambda *_: None)
    raw = load_scene("capillary-1")
    base_dir = raw.pop("_base_dir", None)
    raw["time"].update({"end_s": END_S, "write_interval_s": END_S})
    scene = resolve(raw, base_dir=base_dir)
    margin = scene["quality"]["remesh_settled_above_deg"]
    case = tmp_path / "start-up"
    make_case(scene, case, progress=lambda *_: None)
    assert cli(["run", str(case)]) == 0

    with open(case / "postProcessing" / "rbcFoam" / "remeshes.csv") as f:
        remeshes = list(csv.DictReader(f))
    # one remesh, not on the mesh limits but where the shape settled, after the start-up
    assert len(remeshes) == 1
    assert "settled on a worn mesh" in remeshes[0]["reason"]
    remeshed_at = float(remeshes[0]["time_s"])
    assert remeshed_at > START_UP_S

    rows = RbcCase(case).steps()
    time = np.array([r["time_s"] for r in rows])
    angle = np.array([r["max_non_orthogonality_deg"] for r in rows])
    limit = scene["quality"]["max_non_orthogonality_deg"]
    before = time <= remeshed_at
    assert angle[before].max() < limit - 5
    # no step-to-step alternation: after the first 5 ms (the fastest change of shape, up to
    # +1.7 degrees per step) the worst face wears smoothly, by at most 0.91 degrees per step
    # (measured); the old motion jumped by 3-6 degrees up and down on consecutive steps
    rise = np.diff(angle[before])
    assert np.abs(rise[time[before][1:] > 0.005]).max() < 2.0
    # the fresh mesh is better than the worn one by more than the margin, and the shape that
    # settles on it freezes the flow without asking for another remesh
    after = time > remeshed_at
    assert angle[after].max() < angle[before][-1] - margin
    assert any(r["flow_frozen"] for r, a in zip(rows, after) if a)
    assert rows[-1]["time_s"] == pytest.approx(END_S, rel=1e-6)
