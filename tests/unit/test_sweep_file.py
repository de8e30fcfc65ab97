"""Sweep files: combinations, ranges, zipped groups, names; every error names the key, the value and
what is allowed, and a bad combination is refused before anything is made or run."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest
import yaml

from foamrbc.cli import main
from foamrbc.study import SweepError, build_sweep, load_sweep
from foamrbc.study.sweep import scene_text
from foamrbc.study.hpc import JobSpec, job_script
from foamrbc.resources import scenes_dir


def sweep_file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "study.yaml"
    path.write_text(textwrap.dedent(text))
    return path


def test_product_of_a_list_and_a_log_range_in_order():
    sweep = build_sweep({"base": "smoke", "vary": {"capillary.radius_um": [3.0, 3.5],
                                                   "flow.mean_velocity_m_s": {"log": [2e-4, 2e-3], "n": 3}}})
    assert [tuple(c.values.values()) for c in sweep.combinations] == [
        (3.0, 2e-4), (3.0, 6.32456e-4), (3.0, 2e-3), (3.5, 2e-4), (3.5, 6.32456e-4), (3.5, 2e-3)]
    # the values are in each scene, the rest of the base scene as it was
    c = sweep.combinations[4]
    assert c.scene["capillary"]["radius_um"] == 3.5 and c.scene["flow"]["mean_velocity_m_s"] == 6.32456e-4
    assert c.scene["cells"]["radius_um"] == 2.0  # from smoke.yaml
    assert c.name == "radius_um-3.5_mean_velocity_m_s-0.0006325"
    assert len({c.name for c in sweep.combinations}) == 6


def test_linear_range_zip_group_and_fixed_values():
    sweep = build_sweep({"base": "smoke", "set": {"time.end_s": 4e-4},
                         "vary": {"membrane.shear_modulus_Pa": {"linear": [56.5, 565], "n": 3},
                                  "zip": {"time.dt_s": [1e-4, 5e-5], "time.max_dt_s": [1e-4, 5e-5]}}})
    assert sweep.keys == ["membrane.shear_modulus_Pa", "time.dt_s", "time.max_dt_s"]
    assert len(sweep.combinations) == 6  # 3 x (2 zipped)
    moduli = sorted({c.values["membrane.shear_modulus_Pa"] for c in sweep.combinations})
    assert moduli == [56.5, 310.75, 565.0]
    for c in sweep.combinations:
        assert c.values["time.dt_s"] == c.values["time.max_dt_s"]  # zipped: together
        assert c.scene["time"]["end_s"] == 4e-4


def test_two_sections_with_one_key_name_are_told_apart_in_names():
    sweep = build_sweep({"base": "smoke", "vary": {"time.max_dt_s": [1e-4], "oxygen.max_dt_s": [1e-4, 5e-5]}})
    assert sweep.combinations[0].name == "time_max_dt_s-0.0001_oxygen_max_dt_s-0.0001"


def test_integer_keys_from_a_linear_range_are_integers():
    sweep = build_sweep({"base": "smoke", "vary": {"mesh.gap_cells": {"linear": [3, 5], "n": 3}}})
    assert [c.values["mesh.gap_cells"] for c in sweep.combinations] == [3, 4, 5]
    with pytest.raises(SweepError, match="whole numbers"):
        build_sweep({"base": "smoke", "vary": {"mesh.gap_cells": {"linear": [3, 4], "n": 3}}})


@pytest.mark.parametrize("doc, key, allowed", [
    ({"base": "smoke", "vary": {"capillary.colour": [1]}}, "vary.capillary.colour", "a key of 'capillary'"),
    ({"base": "smoke", "vary": {"capilary.radius_um": [1]}}, "vary.capilary.radius_um", "a section among"),
    ({"base": "smoke", "vary": {"radius_um": [1]}}, "vary.radius_um", "SECTION.KEY"),
    ({"base": "smoke", "vary": {"flow.mean_velocity_m_s": {"log": [0, 1e-3], "n": 3}}},
     "vary.flow.mean_velocity_m_s.log", "> 0"),
    ({"base": "smoke", "vary": {"flow.mean_velocity_m_s": {"log": [1e-4, 1e-3], "n": 0}}},
     "vary.flow.mean_velocity_m_s.n", ">= 1"),
    ({"base": "smoke", "vary": {"flow.mean_velocity_m_s": {"geometric": [1e-4, 1e-3], "n": 2}}},
     "vary.flow.mean_velocity_m_s", "{linear: [a, b], n: N}"),
    ({"base": "smoke", "vary": {"flow.mean_velocity_m_s": []}}, "vary.flow.mean_velocity_m_s", "non-empty"),
    ({"base": "smoke", "vary": {"zip": {"time.dt_s": [1e-4, 5e-5], "time.max_dt_s": [1e-4]}}},
     "vary.zip", "one length"),
    ({"base": "smoke", "vary": {"time.dt_s": [1e-4], "zip": {"time.dt_s": [1e-4]}}}, "vary.zip.time.dt_s",
     "one axis only"),
    ({"base": "smoke", "set": {"time.dt_s": 1e-4}, "vary": {"time.dt_s": [1e-4]}}, "set.time.dt_s",
     "not also swept"),
    ({"base": "no-such-scene", "vary": {"time.dt_s": [1e-4]}}, "base", "a built-in scene"),
    ({"base": "smoke", "vary": {"time.dt_s": [1e-4]}, "runs": 3}, "runs", "a top-level key"),
    ({"base": "smoke"}, "vary", "a mapping of SECTION.KEY"),
])
def test_errors_name_the_key_and_what_is_allowed(doc, key, allowed):
    with pytest.raises(SweepError) as err:
        build_sweep(doc)
    assert err.value.key == key
    assert allowed in str(err.value)


def test_bad_combinations_are_all_reported_before_anything_runs(tmp_path, capsys):
    # the smoke cell (radius 2 um) needs a capillary radius of 2.3 um: 2.0 does not fit, -1 is no radius
    path = sweep_file(tmp_path, """\
        base: smoke
        vary:
          capillary.radius_um: [3.0, 2.0, -1.0]
          flow.mean_velocity_m_s: [2.0e-4, 5.0e-4]
        """)
    out = tmp_path / "study"
    assert main(["sweep", str(path), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert not out.exists(), "nothing may be made for an invalid sweep"
    assert "4 of 6 combinations" in err
    for velocity in ("0.0002", "0.0005"):
        assert f"capillary.radius_um = 2.0, flow.mean_velocity_m_s = {velocity}" in err
        assert f"capillary.radius_um = -1.0, flow.mean_velocity_m_s = {velocity}" in err
    assert "scene key 'cells.radius_um'" in err and "meets a capillary radius of 2" in err
    assert "scene key 'capillary.radius_um': got -1.0; allowed: a number > 0" in err
    assert "radius_um = 3.0" not in err
    assert "Traceback" not in err


def test_check_lists_the_cases(tmp_path, capsys):
    path = sweep_file(tmp_path, "base: smoke\nvary:\n  capillary.radius_um: [3.0, 3.5]\n")
    assert main(["sweep", str(path), "--check"]) == 0
    out = capsys.readouterr().out
    assert "2 valid cases" in out and "radius_um-3.5" in out


def test_a_base_scene_file_next_to_the_sweep_file(tmp_path):
    (tmp_path / "mine.yaml").write_text((scenes_dir() / "smoke.yaml").read_text().replace("radius_um: 3.0", "radius_um: 3.2"))
    sweep = load_sweep(sweep_file(tmp_path, "base: mine.yaml\nvary:\n  flow.mean_velocity_m_s: [2.0e-4]\n"))
    assert sweep.combinations[0].scene["capillary"]["radius_um"] == 3.2
    assert sweep.name == "study"


SHIPPED = sorted((Path(__file__).parents[2] / "cases" / "sweeps").glob("*.yaml"))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_sweeps_are_valid(path):
    sweep = load_sweep(path)
    assert len(sweep.combinations) >= 2
    assert yaml.safe_load(path.read_text())["description"]


def test_shipped_sweeps_by_name():
    assert {p.stem for p in SHIPPED} == {"straight-tube-diameter", "stiffened-cells", "straight-ld-sensitivity",
                                         "narrow-tubes", "hochmuth-tubes"}
    # the narrow-tube experiments' tubes, entered from a wider inlet where the cell does not fit them
    for name, tubes in (("narrow-tubes", {6.6, 4.7}), ("hochmuth-tubes", {6.7, 8.5, 9.7})):
        cases = load_sweep(name).combinations
        assert {round(2 * c.scene["capillary"]["radius_um"], 2) for c in cases} == tubes
        for c in cases:
            cap = c.scene["capillary"]
            assert c.scene["cells"]["shape"] == "evans-fung"
            assert (cap["entrance_radius_um"] is not None) == (cap["radius_um"] < 4.21)
    # one input at a time about the base: the half-capillary-number pair (flow / 2, G0 x 2)
    cases = load_sweep("straight-ld-sensitivity").combinations
    assert len(cases) == 9
    assert sum(c.values["flow.mean_velocity_m_s"] == 2.5e-4 for c in cases) == 1
    assert sum(c.values["membrane.shear_modulus_Pa"] == 113.0 for c in cases) == 1
    sweep = load_sweep("stiffened-cells")
    assert [c.values["membrane.shear_modulus_Pa"] for c in sweep.combinations] == [56.5, 169.5, 565.0]
    assert all(c.scene["capillary"]["profile"] == "table" for c in sweep.combinations)


def test_slurm_job_script_runs_one_single_threaded_worker_per_job():
    script = job_script(JobSpec("slurm", jobs=8, walltime="02:00:00", memory="2GB", queue="compute",
                                account="proj42", prologue=["module load openfoam/v1912"],
                                extra_directives=["--constraint=cpu"]))
    lines = script.splitlines()
    assert lines[0].startswith("#!")
    for directive in ("#SBATCH -p compute", "#SBATCH -A proj42", "#SBATCH --cpus-per-task=1", "#SBATCH -t 02:00:00",
                      "#SBATCH --constraint=cpu"):
        assert directive in lines
    worker = next(line for line in lines if "distributed.cli.dask_worker" in line)
    assert "--nthreads 1" in worker and "--nworkers" not in worker
    assert lines.index("module load openfoam/v1912") < lines.index(worker)


def test_pbs_job_script_asks_for_one_cpu():
    script = job_script(JobSpec("pbs", queue="workq", memory="3GB", walltime="01:00:00"))
    assert "#PBS -q workq" in script and "#PBS -l select=1:ncpus=1:mem=3GB" in script
    assert "#PBS -l walltime=01:00:00" in script
    assert "--nthreads 1" in script


def test_print_job_script_from_the_command_line(tmp_path, capsys):
    path = sweep_file(tmp_path, "base: smoke\nvary:\n  capillary.radius_um: [3.0, 3.5]\n")
    assert main(["sweep", str(path), "--cluster", "slurm", "--queue", "short", "--print-job-script"]) == 0
    assert "#SBATCH -p short" in capsys.readouterr().out


def test_the_report_draws_a_zipped_group_as_one_axis():
    import pandas as pd

    from foamrbc.study.report import independent_keys

    # radius zipped with its reference diameter, velocity zipped with its steps, times two moduli
    rows = [{"capillary.radius_um": r, "flow.reference_diameter_um": 2 * r, "flow.mean_velocity_m_s": u,
             "time.dt_s": 0.05 / u * 1e-6, "membrane.shear_modulus_Pa": g, "capillary.entrance_radius_um": e}
            for r, e in ((2.35, 4.5), (4.25, None)) for u in (5e-4, 2e-3) for g in (56.5, 34.15)]
    frame = pd.DataFrame(rows)
    keys = list(rows[0])
    assert independent_keys(frame, keys) == ["capillary.radius_um", "flow.mean_velocity_m_s",
                                             "membrane.shear_modulus_Pa"]
    # a product of two keys keeps both
    assert independent_keys(frame, ["flow.mean_velocity_m_s", "membrane.shear_modulus_Pa"]) == [
        "flow.mean_velocity_m_s", "membrane.shear_modulus_Pa"]


def test_a_kinetics_key_can_be_swept(tmp_path):
    """kinetics is validated by its own module; its number keys are sweepable and land in the scene."""
    path = tmp_path / "s.yaml"
    path.write_text("sweep: k\nbase: smoke\nset: {physics.species: true}\nvary:\n  kinetics.rate_scale: [0.5, 2.0]\n")
    sweep = load_sweep(path)
    assert [scene_text(c).count("rate_scale: 2.0") for c in sweep.combinations] == [0, 1]
    path.write_text("sweep: k\nbase: smoke\nvary:\n  kinetics.solver: [1, 2]\n")
    with pytest.raises(SweepError, match="kinetics.solver"):
        load_sweep(path)


def test_a_study_made_before_a_new_key_still_resumes(tmp_path):
    # a case whose scene.yaml predates a key (here cells.offsets_um, default null) is the scene the
    # sweep gives if that key is at its default; any other difference is refused
    from foamrbc.errors import FoamrbcError
    from foamrbc.study.execute import case_dir, prepare

    sweep = load_sweep(sweep_file(tmp_path, "base: smoke\nvary:\n  capillary.radius_um: [3.0]\n"))
    combination = sweep.combinations[0]
    raw = yaml.safe_load(scene_text(combination))
    assert "offsets_um" in raw["cells"] and raw["cells"]["offsets_um"] is None
    del raw["cells"]["offsets_um"]
    case = case_dir(tmp_path / "study", combination.name)
    case.mkdir(parents=True)
    (case / "scene.yaml").write_text(yaml.safe_dump(raw, sort_keys=False))
    prepare(sweep, tmp_path / "study")  # no error: the same scene

    raw["cells"]["spacing_um"] = 12.0  # a real difference
    (case / "scene.yaml").write_text(yaml.safe_dump(raw, sort_keys=False))
    with pytest.raises(FoamrbcError, match="another scene"):
        prepare(sweep, tmp_path / "study")
