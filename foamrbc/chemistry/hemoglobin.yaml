# Two-state (MWC) hemoglobin–oxygen kinetics: the single source of truth.
#
# Everything else (the NumPy/SciPy model, the Cantera mechanisms, the flat
# coefficient files for the OpenFOAM ODE engine) is generated from this file
# by foamrbc.chemistry.mechanism.load_mechanism().  Edit values here only.
#
# Notation of the seed paper: h_i^j is the concentration of the tetramer
# H_i^j in allosteric state j (T or R) carrying i = 0..4 O2.  Species names
# below are Hi_j.  Concentrations are of tetramers (5.2 mM tetramer = 20.8 mM
# heme); saturation SO2 = 1/4 sum(i h_i) / sum(h_i) over both states.
#
# Values are given in the units the literature uses; the loader converts to
# SI (mol/m3, m3/(mol s), 1/s, Pa).  Tags as in docs/reference/parameters.md:
# [S] seed paper, [L] literature, [D] derived here, [C] our choice.

name: hemoglobin-MWC-two-state
description: >
  Ten tetramer species H_i^j (i = 0..4 O2 bound, j = T, R) and dissolved O2;
  26 one-way reactions: O2 binding and release in each state and T<->R
  switching at every ligation level, with one common factor on all
  bimolecular on-rates calibrated so that P50 = 27 mmHg.

temperature: {value: 310.15, units: K, source: "[L] 37 C; Physiolibrary constants are for 37 C, pH 7.4. Only sets Cantera's isothermal state."}

parameters:
  L0:
    value: 7.0529e6
    units: "1"
    source: "[L] Physiolibrary Allosteric_Hemoglobin_MWC (37 C, pH 7.4): L0 = [T0]/[R0]"
  K_R:
    value: 0.672
    units: uM
    source: "[L] Physiolibrary Allosteric_Hemoglobin_MWC: per-site O2 dissociation constant of the R state (uncalibrated)"
  c:
    value: 0.00431555
    units: "1"
    source: "[L] Physiolibrary Allosteric_Hemoglobin_MWC: c = K_R/K_T, so K_T = 155.7 uM"
  k_on_R:
    value: 6.0e7
    units: 1/(M s)
    source: "[L] R-state per-site on-rate; alpha/beta chains 3.2e7 / 8.2e7 at 20 C (J. Biol. Chem. 292:2542, 2017, Table 2)"
  k_on_T:
    value: 1.0e7
    units: 1/(M s)
    source: "[L] T-state per-site on-rate, 3-12e6 reported (Unzai et al. 1998; unverified here)"
  k_RT0:
    value: 5.0e4
    units: 1/s
    source: "[L] R0 -> T0 switching in ~20 us (Eaton et al. 1999 review)"
  phi:
    value: 0.2
    units: "1"
    source: "[L] linear free-energy split of the switching rates, k_RT,i = k_RT0 c^(i phi) (Henry et al. 1997; unverified here). Changes speed only, not the equilibrium curve."
  beta:
    value: 1.34e-3
    units: mol/(m3 mmHg)
    source: "[L] O2 solubility in plasma, 0.003 mL O2/dL/mmHg; also used for the cytosol"

# Calibration, as the seed did it: one factor F multiplies every bimolecular
# on-rate (k_on_R and k_on_T).  The off-rates are fixed at the uncalibrated
# literature values k_off_j = k_on_j * K_j (K_T = K_R / c); they are
# first-order and, unlike the on-rates, were not corrected for temperature.
# Hence the calibrated dissociation constants are K_j / F: K_R and K_T move
# together, c = K_R/K_T and L0 are unchanged, and because in MWC the
# half-saturation O2 concentration is proportional to K_R at fixed (L0, c),
# P50 = P50(F = 1) / F exactly.  Switching rates do not involve F.
calibration:
  target_P50: {value: 27.0, units: mmHg, source: "[S] seed: model gives 27 mmHg (measured 26.8, Weibel)"}
  scales: [k_on_R, k_on_T]
  # Computed by `python -m foamrbc.chemistry.calibration --write`; the tests
  # fail if it is stale.  Dimensionless.
  on_rate_factor: 1.0415949370085797

# Rate laws, per reaction kind (i = O2 bound on the hemoglobin reactant,
# s = statistical factor listed with each reaction):
#   binding  Hi_j + O2 => H(i+1)_j   k = s * F * k_on_j             s = 4 - i (free sites)
#   release  Hi_j => H(i-1)_j + O2   k = s * k_on_j * K_j           s = i     (occupied sites)
#   R_to_T   Hi_R => Hi_T            k = k_RT0 * c^(i phi)
#   T_to_R   Hi_T => Hi_R            k = k_RT0 * c^(i phi) / (L0 c^i)   (detailed balance)
# The loader checks every reaction against these rules, so the file cannot
# drift away from the analytic MWC equilibrium the tests compare with.
species:
  - {name: O2, state: null, bound_O2: 0, description: dissolved O2}
  - {name: H0_T, state: T, bound_O2: 0}
  - {name: H1_T, state: T, bound_O2: 1}
  - {name: H2_T, state: T, bound_O2: 2}
  - {name: H3_T, state: T, bound_O2: 3}
  - {name: H4_T, state: T, bound_O2: 4}
  - {name: H0_R, state: R, bound_O2: 0}
  - {name: H1_R, state: R, bound_O2: 1}
  - {name: H2_R, state: R, bound_O2: 2}
  - {name: H3_R, state: R, bound_O2: 3}
  - {name: H4_R, state: R, bound_O2: 4}

reactions:
  # O2 binding, T state
  - {equation: "H0_T + O2 => H1_T", kind: binding, state: T, i: 0, statistical_factor: 4}
  - {equation: "H1_T + O2 => H2_T", kind: binding, state: T, i: 1, statistical_factor: 3}
  - {equation: "H2_T + O2 => H3_T", kind: binding, state: T, i: 2, statistical_factor: 2}
  - {equation: "H3_T + O2 => H4_T", kind: binding, state: T, i: 3, statistical_factor: 1}
  # O2 binding, R state
  - {equation: "H0_R + O2 => H1_R", kind: binding, state: R, i: 0, statistical_factor: 4}
  - {equation: "H1_R + O2 => H2_R", kind: binding, state: R, i: 1, statistical_factor: 3}
  - {equation: "H2_R + O2 => H3_R", kind: binding, state: R, i: 2, statistical_factor: 2}
  - {equation: "H3_R + O2 => H4_R", kind: binding, state: R, i: 3, statistical_factor: 1}
  # O2 release, T state
  - {equation: "H1_T => H0_T + O2", kind: release, state: T, i: 1, statistical_factor: 1}
  - {equation: "H2_T => H1_T + O2", kind: release, state: T, i: 2, statistical_factor: 2}
  - {equation: "H3_T => H2_T + O2", kind: release, state: T, i: 3, statistical_factor: 3}
  - {equation: "H4_T => H3_T + O2", kind: release, state: T, i: 4, statistical_factor: 4}
  # O2 release, R state
  - {equation: "H1_R => H0_R + O2", kind: release, state: R, i: 1, statistical_factor: 1}
  - {equation: "H2_R => H1_R + O2", kind: release, state: R, i: 2, statistical_factor: 2}
  - {equation: "H3_R => H2_R + O2", kind: release, state: R, i: 3, statistical_factor: 3}
  - {equation: "H4_R => H3_R + O2", kind: release, state: R, i: 4, statistical_factor: 4}
  # allosteric switching R -> T
  - {equation: "H0_R => H0_T", kind: R_to_T, i: 0}
  - {equation: "H1_R => H1_T", kind: R_to_T, i: 1}
  - {equation: "H2_R => H2_T", kind: R_to_T, i: 2}
  - {equation: "H3_R => H3_T", kind: R_to_T, i: 3}
  - {equation: "H4_R => H4_T", kind: R_to_T, i: 4}
  # allosteric switching T -> R
  - {equation: "H0_T => H0_R", kind: T_to_R, i: 0}
  - {equation: "H1_T => H1_R", kind: T_to_R, i: 1}
  - {equation: "H2_T => H2_R", kind: T_to_R, i: 2}
  - {equation: "H3_T => H3_R", kind: T_to_R, i: 3}
  - {equation: "H4_T => H4_R", kind: T_to_R, i: 4}
