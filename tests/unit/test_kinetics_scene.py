"""The kinetics scene (settings, results.h5, report) and the coefficient export."""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml

import foamrbc
from foamrbc.chemistry import load_mechanism
from foamrbc.chemistry.foam_export import flat_coefficients, foam_dictionary, write_json
from foamrbc.chemistry.kinetics_scene import (
    KINETICS_DEFAULTS,
    output_times_s,
    run_kinetics_case,
    validate_kinetics_settings,
)
from foamrbc.chemistry.mwc_equilibrium import equilibrium_hemoglobin_molm3
from foamrbc.chemistry.scipy_model import MassActionModel
from foamrbc.errors import SceneError

REPO = Path(__file__).resolve().parents[2]


def test_defaults_validate_to_themselves():
    settings = validate_kinetics_settings({})
    assert settings["closed_volume"]["heme_molm3"] == 20.8
    assert settings["steps_mmHg"] == {"loading": [40.0, 100.0], "unloading": [100.0, 40.0]}
    assert validate_kinetics_settings(settings) == settings
    assert validate_kinetics_settings(None) == settings
    assert set(settings) == set(KINETICS_DEFAULTS)


def test_case_file_is_a_valid_kinetics_scene():
    doc = yaml.safe_load((REPO / "cases" / "kinetics.yaml").read_text())
    assert doc["scene"] == "kinetics"
    assert doc["physics"] == {"flow": False, "species": False}
    assert validate_kinetics_settings(doc["kinetics"])["solver"]["engine"] == "scipy"


@pytest.mark.parametrize(
    "settings, key",
    [
        ({"colour": 1}, "kinetics.colour"),
        ({"phi": 1.5}, "kinetics.phi"),
        ({"phi": "0.2"}, "kinetics.phi"),
        ({"phi_table": [0.1, -0.1]}, "kinetics.phi_table[1]"),
        ({"phi_table": []}, "kinetics.phi_table"),
        ({"steps_mmHg": {"loading": [40, 800]}}, "kinetics.steps_mmHg.loading[1]"),
        ({"steps_mmHg": {"loading": [-1, 100]}}, "kinetics.steps_mmHg.loading[0]"),
        ({"steps_mmHg": {"loading": [40, 40]}}, "kinetics.steps_mmHg.loading"),
        ({"steps_mmHg": {"loading": 40}}, "kinetics.steps_mmHg.loading"),
        ({"steps_mmHg": {"bad name": [40, 100]}}, "kinetics.steps_mmHg.bad name"),
        ({"equilibrium": {"po2_max_mmHg": 900}}, "kinetics.equilibrium.po2_max_mmHg"),
        ({"equilibrium": {"po2_min_mmHg": 50, "po2_max_mmHg": 20}}, "kinetics.equilibrium.po2_max_mmHg"),
        ({"equilibrium": {"points": 1.5}}, "kinetics.equilibrium.points"),
        ({"equilibrium": {"step": 1}}, "kinetics.equilibrium.step"),
        ({"times": {"end_s": 0}}, "kinetics.times.end_s"),
        ({"times": {"first_output_s": 1.0, "end_s": 0.1}}, "kinetics.times.end_s"),
        ({"times": {"outputs_per_decade": True}}, "kinetics.times.outputs_per_decade"),
        ({"closed_volume": {"heme_molm3": -20.8}}, "kinetics.closed_volume.heme_molm3"),
        ({"closed_volume": {"heme_molm3": 0}}, "kinetics.closed_volume.heme_molm3"),
        ({"closed_volume": 5}, "kinetics.closed_volume"),
        ({"solver": {"engine": "matlab"}}, "kinetics.solver.engine"),
        ({"solver": {"engine": "cantera", "method": "Radau"}}, "kinetics.solver.method"),
        ({"solver": {"rtol": 0}}, "kinetics.solver.rtol"),
        ({"solver": {"atol_molm3": -1}}, "kinetics.solver.atol_molm3"),
        ({"cross_check": "yes"}, "kinetics.cross_check"),
        ({"mechanism": "/no/such/file.yaml"}, "kinetics.mechanism"),
    ],
)
def test_invalid_settings_name_the_key(settings, key):
    with pytest.raises(SceneError) as info:
        validate_kinetics_settings(settings)
    assert info.value.key == key


def test_output_times_start_at_zero_and_are_log_spaced():
    t = output_times_s({"first_output_s": 1e-6, "end_s": 1e-2, "outputs_per_decade": 10})
    assert t[0] == 0.0 and t[1] == pytest.approx(1e-6) and t[-1] == pytest.approx(1e-2)
    assert t.size == 42


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    case_dir = tmp_path_factory.mktemp("kinetics")
    settings = {"phi_table": [0.2, 0.5], "times": {"outputs_per_decade": 8}, "equilibrium": {"points": 61}}
    return case_dir, run_kinetics_case(case_dir, settings, progress=False)


def test_scene_summary(case):
    _, summary = case
    assert summary["p50_mmHg"] == pytest.approx(27.0, abs=0.1)
    assert 2.5 <= summary["hill_n_at_p50"] <= 3.0
    assert set(summary["transients"]) == {"loading_fixed", "loading_closed", "unloading_fixed", "unloading_closed"}
    for t in summary["transients"].values():
        assert 0 < t["half_time_s"] < t["t90_s"]
        assert t["max_abs_so2_difference_cross_check"] < 1e-5
    # slower switching (larger phi) loads more slowly
    rows = summary["phi_table"]
    assert rows[1]["loading_half_time_s"] > rows[0]["loading_half_time_s"]


def test_results_file_layout_and_units(case):
    case_dir, summary = case
    with h5py.File(case_dir / "results.h5") as f:
        assert f.attrs["foamrbc_version"] == foamrbc.__version__
        assert f.attrs["P50_mmHg"] == pytest.approx(summary["p50_mmHg"])
        assert f.attrs["on_rate_factor"] == pytest.approx(summary["on_rate_factor"])
        assert f["equilibrium/po2_mmHg"].attrs["units"] == "mmHg"
        assert f["equilibrium/so2"].shape == (61,)
        g = f["transients/loading_fixed"]
        assert g["t_s"].attrs["units"] == "s"
        assert g["hemoglobin_molm3"].shape == (g["t_s"].shape[0], 10)
        assert g.attrs["half_time_s"] == pytest.approx(summary["transients"]["loading_fixed"]["half_time_s"])
        assert "so2_cross_check" in g
        assert list(f["phi_table/phi"][:]) == [0.2, 0.5]
        assert f["phi_table/loading_half_time_s"].attrs["units"] == "s"
        assert len(f["mechanism/reactions"]) == 26
        datasets = []
        f.visititems(lambda n, o: datasets.append(o) if isinstance(o, h5py.Dataset) else None)
        for ds in datasets:
            if ds.dtype.kind == "f":
                assert "units" in ds.attrs, ds.name


def test_report_has_page_and_figures(case):
    case_dir, _ = case
    page = (case_dir / "report" / "index.html").read_text()
    for png in ("equilibrium.png", "transients_fixed.png", "transients_closed.png", "phi_table.png"):
        assert (case_dir / "report" / png).stat().st_size > 1000
        assert png in page


# ---- coefficient export for the OpenFOAM engine ---------------------------------------


def test_flat_coefficients_reproduce_the_rate_equations(tmp_path):
    mech = load_mechanism()
    d = json.loads(write_json(mech, tmp_path / "hb.json").read_text())
    model = MassActionModel(mech)
    o2 = float(mech.o2_concentration_molm3(55.0))
    y_model = model.state(o2, equilibrium_hemoglobin_molm3(mech, 0.3 * o2, 5.2))
    # the same state in the export's species order
    c = np.array([y_model[model.names.index(n)] for n in d["species"]])
    dcdt = np.zeros_like(c)
    for r in range(d["nReactions"]):
        a, b = d["reactantA"][r], d["reactantB"][r]
        rate = d["rateConstant"][r] * c[a] * (c[b] if b >= 0 else 1.0)
        dcdt[a] -= rate
        if b >= 0:
            dcdt[b] -= rate
        dcdt[d["productA"][r]] += rate
        if d["productB"][r] >= 0:
            dcdt[d["productB"][r]] += rate
    expected = model.rhs(0.0, y_model)
    assert np.allclose([expected[model.names.index(n)] for n in d["species"]], dcdt, rtol=1e-13, atol=1e-12)


def test_foam_dictionary_lists_have_declared_lengths():
    text = foam_dictionary(load_mechanism())
    assert text.startswith("FoamFile")
    for key in ("reactantA", "reactantB", "productA", "productB", "rateConstant"):
        line = next(l for l in text.splitlines() if l.startswith(key))
        n, body = line.split(None, 1)[1].split("(", 1)
        assert int(n) == 26 and len(body.rstrip(");").split()) == 26
    assert flat_coefficients(load_mechanism())["o2Index"] == 0
