"""OpenFOAM engine: one 0D transient with the C++ hemoglobinKinetics ODE system.

`run_openfoam_transient` writes a case (``system/controlDict``,
``constant/hemoglobinKinetics`` from `foam_export` — the coefficients, the
same file rbcFoam reads — and ``system/kineticsRunDict``, the run),
runs the ``foamrbcHbKinetics`` utility through `foamrbc.foam.run_program`
and reads its CSV.  The step is the one of `transients`: hemoglobin starts in
equilibrium with ``po2_from`` (the analytic MWC distribution, the same
numbers the SciPy and Cantera engines start from), dissolved O2 is set to
``po2_to`` at t = 0 and then held (``fixed_po2``) or left to binding
(``closed_volume``).

The solvers are OpenFOAM's libODE ones; these three are the stiff solvers
with error control that use the analytic Jacobian:
``seulex`` (linearly implicit Euler extrapolation), ``rodas23`` and
``Rosenbrock34``.  Tolerances mean what OpenFOAM makes of them: per
component, |err_i| <= absTol + relTol·|c_i| in the max norm (not SciPy's
RMS norm), with absTol in mol/m³.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from foamrbc.foam import build, find_installation, run_program

from .foam_export import write_foam_dictionary
from .mechanism import Mechanism
from .transients import MODES, O2Step, initial_state
from .units import MMHG_PA

PROGRAM = "foamrbcHbKinetics"
OPENFOAM_SOLVERS = ("seulex", "rodas23", "Rosenbrock34")
_OPENFOAM_MODE = {"fixed_po2": "fixedPO2", "closed_volume": "closedVolume"}

#: Default tolerances, the SciPy engine's: with these all three solvers stay
#: within 1e-9 in SO2 of a converged reference on the 40 <-> 100 mmHg steps,
#: far inside the 1e-5 the issue asks for (tests/test_kinetics_openfoam.py;
#: benchmarks/kinetics_openfoam_work_precision.py for cheaper settings).
DEFAULT_RTOL = 1e-8
DEFAULT_ATOL_MOLM3 = 1e-12

#: OpenFOAM dimension sets [kg m s K mol A cd] of the run dictionary's entries
_PRESSURE = "[1 -1 -2 0 0 0 0]"
_CONCENTRATION = "[0 -3 0 0 1 0 0]"

_HEAD = 'FoamFile {{ version 2.0; format ascii; class dictionary; location "{loc}"; object {obj}; }}\n'


def state_order(mech: Mechanism) -> tuple[str, ...]:
    """Columns of the returned states: dissolved O2, then hemoglobin (SciPy's order)."""
    return (mech.o2_name,) + tuple(sp.name for sp in mech.hemoglobin_species)


def default_tetramer_molm3() -> float:
    """Tetramer concentration of the kinetics scene's closed volume (20.8 mM heme / 4)."""
    from .kinetics_scene import KINETICS_DEFAULTS

    return KINETICS_DEFAULTS["closed_volume"]["heme_molm3"] / 4.0


@dataclass
class OpenFOAMTransient:
    """What one run of the utility gives: output times, SO2, the state in
    mol/m³ (rows = times, columns = `species`: dissolved O2, then the
    hemoglobin species, the order of `scipy_model.MassActionModel`), and its
    work figures (summed over `repeat` identical integrations)."""

    t_s: np.ndarray
    so2: np.ndarray
    states_molm3: np.ndarray
    po2_mmHg: np.ndarray
    species: tuple[str, ...]
    solver: str
    rtol: float
    atol: float
    repeat: int
    wall_time_s: float
    n_solve_calls: int
    n_derivatives: int
    n_jacobians: int
    n_stationary: int  # solve calls that found the cell in equilibrium and skipped the solver
    case_dir: Path
    info: dict = field(default_factory=dict)

    @property
    def wall_time_per_run_s(self) -> float:
        return self.wall_time_s / self.repeat


def _foam_list(values) -> str:
    values = list(values)
    return f"{len(values)}(" + " ".join(repr(float(v)) for v in values) + ")"


def write_transient_case(
    case_dir: Path,
    mech: Mechanism,
    mode: str,
    po2_from_mmHg: float,
    po2_to_mmHg: float,
    times_s,
    tetramer_molm3: float,
    solver: str,
    rtol: float,
    atol: float,
    initial: str = "explicit",
    initial_step_s: float | None = None,
    repeat: int = 1,
    max_steps: int = 1_000_000,
    output: str = "kinetics.csv",
    write_rates: bool = False,
) -> Path:
    """Write the 0D case; `initial` = "explicit" (Python's analytic equilibrium)
    or "equilibrium" (computed by the C++ class from its rate constants)."""
    if mode not in MODES:
        raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
    if initial not in ("explicit", "equilibrium"):
        raise ValueError(f"initial must be 'explicit' or 'equilibrium', got {initial!r}")
    case_dir = Path(case_dir)
    (case_dir / "system").mkdir(parents=True, exist_ok=True)
    (case_dir / "system" / "controlDict").write_text(
        _HEAD.format(loc="system", obj="controlDict")
        + "application foamrbcHbKinetics;\nstartFrom startTime;\nstartTime 0;\nstopAt endTime;\n"
        "endTime 1;\ndeltaT 1;\nwriteControl timeStep;\nwriteInterval 1;\n"
    )
    (case_dir / "constant").mkdir(exist_ok=True)
    write_foam_dictionary(mech, case_dir / "constant" / "hemoglobinKinetics")

    _, h0 = initial_state(mech, O2Step("step", po2_from_mmHg, po2_to_mmHg), tetramer_molm3)
    pressure, conc = _PRESSURE, _CONCENTRATION
    hb_names = [sp.name for sp in mech.hemoglobin_species]
    if initial == "explicit":
        hemoglobin = "    hemoglobin      explicit;\n    concentrations\n    {\n" + "".join(
            f"        {name} {conc} {float(h)!r};\n" for name, h in zip(hb_names, h0)) + "    }\n"
    else:
        hemoglobin = ("    hemoglobin      equilibrium;\n"
                      f"    equilibriumPO2  {pressure} {po2_from_mmHg * MMHG_PA!r};\n"
                      f"    tetramerConcentration {conc} {float(tetramer_molm3)!r};\n")
    times_s = np.asarray(times_s, dtype=float)
    text = (
        _HEAD.format(loc="system", obj="kineticsRunDict")
        + f"// step {po2_from_mmHg!r} -> {po2_to_mmHg!r} mmHg, written by foamrbc.chemistry.openfoam_engine\n"
        + f"mode            {_OPENFOAM_MODE[mode]};\n"
        + "initialState\n{\n"
        + f"    PO2             {pressure} {po2_to_mmHg * MMHG_PA!r};\n"
        + hemoglobin
        + "}\n"
        + f"outputTimes     {_foam_list(times_s)};\n"
        + "ODESolver\n{\n"
        + f"    solver      {solver};\n    relTol      {float(rtol)!r};\n    absTol      {float(atol)!r};\n"
        + f"    maxSteps    {int(max_steps)};\n}}\n"
        + (f"initialStep     {float(initial_step_s)!r};\n" if initial_step_s else "")
        + f"repeat          {int(repeat)};\n"
        + f"writeRates      {'true' if write_rates else 'false'};\n"
        + f'output          "{output}";\n'
    )
    (case_dir / "system" / "kineticsRunDict").write_text(text)
    return case_dir


def read_transient_csv(path: Path) -> tuple[dict, tuple[str, ...], np.ndarray]:
    """(the '# key value' lines, column names, data) of the utility's CSV."""
    info: dict = {}
    columns: tuple[str, ...] = ()
    rows: list[list[float]] = []
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            if line.startswith("#"):
                parts = line[1:].split(None, 1)
                if len(parts) == 2:
                    info[parts[0]] = parts[1].strip()
            elif not columns:
                columns = tuple(line.strip().split(","))
            elif line.strip():
                rows.append([float(v) for v in line.split(",")])
    data = np.array(rows, dtype=float).reshape(len(rows), len(columns))
    return info, columns, data


def run_openfoam_case(
    mechanism: Mechanism,
    mode: str,
    po2_from: float,
    po2_to: float,
    times,
    solver: str = "seulex",
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL_MOLM3,
    workdir: Path | str | None = None,
    tetramer_molm3: float | None = None,
    initial: str = "explicit",
    initial_step_s: float | None = None,
    repeat: int = 1,
    env: dict[str, str] | None = None,
) -> OpenFOAMTransient:
    """Run one transient (PO2 in mmHg, times in s from the step) and keep its work figures.

    `env`: environment to run the utility in; by default foamrbc's C++ is
    built (a no-op when current) and its build directory is used.
    """
    tetramer = default_tetramer_molm3() if tetramer_molm3 is None else float(tetramer_molm3)
    if env is None:
        bd = build(progress=lambda *_: None)
        # the build directory of *these* sources, even if a file changes meanwhile
        env = find_installation().runtime_env(bd.bin, bd.lib)
    if workdir is None:
        workdir = Path(tempfile.mkdtemp(prefix="foamrbc-hb-"))
    case = write_transient_case(Path(workdir), mechanism, mode, po2_from, po2_to, times, tetramer, solver,
                                rtol, atol, initial=initial, initial_step_s=initial_step_s, repeat=repeat)
    run_program(PROGRAM, case, env=env)
    info, columns, data = read_transient_csv(case / "kinetics.csv")
    written = [c.split("[")[0] for c in columns[3:]]
    species = state_order(mechanism)
    if sorted(written) != sorted(species):
        raise RuntimeError(f"{PROGRAM} wrote species {written}, the mechanism has {species}")
    states = data[:, 3:][:, [written.index(name) for name in species]]
    return OpenFOAMTransient(
        t_s=data[:, 0],
        so2=data[:, 1],
        states_molm3=states,
        po2_mmHg=data[:, 2] / MMHG_PA,
        species=species,
        solver=solver,
        rtol=float(rtol),
        atol=float(atol),
        repeat=int(info.get("repeat", repeat)),
        wall_time_s=float(info["integrationWallTime"]),
        n_solve_calls=int(info["nSolveCalls"]),
        n_derivatives=int(info["nDerivatives"]),
        n_jacobians=int(info["nJacobians"]),
        n_stationary=int(info["nStationary"]),
        case_dir=case,
        info=info,
    )


def run_openfoam_transient(
    mechanism: Mechanism,
    mode: str,
    po2_from: float,
    po2_to: float,
    times,
    solver: str = "seulex",
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL_MOLM3,
    workdir: Path | str | None = None,
    tetramer_molm3: float | None = None,
    initial: str = "explicit",
    env: dict[str, str] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(times [s], SO2, states [O2, hemoglobin...] in mol/m³) of one PO2 step
    (mmHg) in `mode` ("fixed_po2" or "closed_volume"), solved by OpenFOAM."""
    run = run_openfoam_case(mechanism, mode, po2_from, po2_to, times, solver=solver, rtol=rtol, atol=atol,
                            workdir=workdir, tetramer_molm3=tetramer_molm3, initial=initial, env=env)
    return run.t_s, run.so2, run.states_molm3
