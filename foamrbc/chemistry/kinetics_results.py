"""Write the kinetics scene's results.h5: every dataset carries its units.

Layout:
  /                      attrs: foamrbc_version, P50_mmHg, hill_n_at_P50, on_rate_factor, ...
  /mechanism             species, reactions, rate constants (SI) as used
  /equilibrium           po2_mmHg, so2, hill_n
  /transients/<step>_<fixed|closed>
                         t_s, so2, po2_mmHg, o2_molm3, hemoglobin_molm3
                         [+ so2_cross_check from the other engine]
  /phi_table             phi, <step>_half_time_s, <step>_t90_s
"""

from __future__ import annotations

import datetime
from pathlib import Path

import h5py
import numpy as np
import yaml

import foamrbc

from .mechanism import Mechanism


def _dataset(group, name: str, data, units: str, description: str = ""):
    ds = group.create_dataset(name, data=data)
    ds.attrs["units"] = units
    if description:
        ds.attrs["description"] = description
    return ds


def _strings(values) -> np.ndarray:
    return np.array([str(v) for v in values], dtype=h5py.string_dtype())


def write_results(path: Path, mech: Mechanism, settings: dict, summary: dict, equilibrium: dict, transients: dict) -> Path:
    path = Path(path)
    with h5py.File(path, "w") as f:
        f.attrs["foamrbc_version"] = foamrbc.__version__
        f.attrs["scene"] = "kinetics"
        f.attrs["created_utc"] = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
        f.attrs["settings_yaml"] = yaml.safe_dump(settings, sort_keys=False)
        f.attrs["mechanism_file"] = str(mech.source_path)
        f.attrs["P50_mmHg"] = summary["p50_mmHg"]
        f.attrs["P50_uncalibrated_mmHg"] = summary["p50_uncalibrated_mmHg"]
        f.attrs["P50_target_mmHg"] = mech.p50_target_mmHg
        f.attrs["hill_n_at_P50"] = summary["hill_n_at_p50"]
        f.attrs["on_rate_factor"] = mech.on_rate_factor
        f.attrs["phi"] = mech.phi
        f.attrs["engine"] = settings["solver"]["engine"]
        f.attrs["method"] = settings["solver"]["method"]
        f.attrs["rtol"] = settings["solver"]["rtol"]
        f.attrs["atol_molm3"] = settings["solver"]["atol_molm3"]

        g = f.create_group("mechanism")
        g.attrs["name"] = mech.name
        for name, value, units in (
            ("L0", mech.L0, "1"), ("c", mech.c, "1"), ("phi", mech.phi, "1"),
            ("K_R_molm3", mech.K_R_molm3, "mol/m3"), ("K_T_molm3", mech.K_T_molm3, "mol/m3"),
            ("beta_molm3_per_mmHg", float(mech.o2_concentration_molm3(1.0)), "mol/(m3 mmHg)"),
            ("on_rate_factor", mech.on_rate_factor, "1"), ("temperature_K", mech.temperature_K, "K"),
        ):
            g.attrs[name] = value
        g.create_dataset("species", data=_strings(mech.species_names))
        g.create_dataset("reactions", data=_strings(r.equation for r in mech.reactions))
        _dataset(g, "rate_constants", mech.rate_constants(), "m3/(mol s) for binding, 1/s otherwise",
                 "as used, statistical factors included")

        g = f.create_group("equilibrium")
        g.attrs["P50_mmHg"] = summary["p50_mmHg"]
        g.attrs["hill_n_at_P50"] = summary["hill_n_at_p50"]
        _dataset(g, "po2_mmHg", equilibrium["po2_mmHg"], "mmHg")
        _dataset(g, "so2", equilibrium["so2"], "1", "analytic MWC equilibrium saturation")
        _dataset(g, "hill_n", equilibrium["hill_n"], "1", "d ln(S/(1-S)) / d ln PO2")

        root = f.create_group("transients")
        hemoglobin_names = _strings(s.name for s in mech.hemoglobin_species)
        for label, (tr, cross) in transients.items():
            g = root.create_group(label)
            traj = tr.trajectory
            for key in ("po2_before_mmHg", "po2_after_mmHg"):
                g.attrs[key] = getattr(tr.step, key)
            g.attrs["mode"] = tr.mode
            g.attrs["so2_initial"] = tr.so2_initial
            g.attrs["so2_final"] = tr.so2_final
            g.attrs["po2_final_mmHg"] = float(mech.po2_mmHg(tr.o2_final_molm3))
            g.attrs["half_time_s"] = tr.half_time_s
            g.attrs["t90_s"] = tr.t90_s
            g.attrs["relaxation_time_s"] = tr.relaxation_time_s
            g.attrs["engine"] = traj.engine
            g.attrs["method"] = traj.method
            g.attrs["rtol"] = traj.rtol
            g.attrs["atol_molm3"] = traj.atol
            _dataset(g, "t_s", traj.t_s, "s")
            _dataset(g, "so2", traj.so2, "1")
            _dataset(g, "po2_mmHg", tr.po2_mmHg, "mmHg", "free O2 as partial pressure (held in fixed mode)")
            _dataset(g, "o2_molm3", traj.o2_molm3, "mol/m3", "free dissolved O2")
            ds = _dataset(g, "hemoglobin_molm3", traj.hemoglobin_molm3, "mol/m3", "tetramer concentrations")
            ds.attrs["species"] = hemoglobin_names
            if cross is not None:
                ds = _dataset(g, "so2_cross_check", cross.so2, "1", f"same transient by {cross.engine} {cross.method}")
                ds.attrs["max_abs_difference"] = float(np.abs(cross.so2 - traj.so2).max())

        g = f.create_group("phi_table")
        rows = summary["phi_table"]
        _dataset(g, "phi", [r["phi"] for r in rows], "1")
        for key in rows[0]:
            if key != "phi":
                _dataset(g, key, [r[key] for r in rows], "s", "fixed PO2")
    return path
