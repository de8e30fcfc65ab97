# Hemoglobin chemistry alone: equilibrium curve, PO2-step transients and the
# effect of the switching split phi.  No mesh, no flow.
# Run:  foamrbc run cases/kinetics.yaml   (results.h5 and report/index.html in the case)
scene: kinetics
description: >
  Two-state MWC hemoglobin kinetics (10 species, 26 one-way reactions), on-rates
  calibrated to P50 = 27 mmHg: SO2(PO2), loading 40 -> 100 mmHg and unloading
  100 -> 40 mmHg with PO2 held and in a closed volume, and half-times against phi.
physics: {flow: false, species: false}
kinetics:
  mechanism: null              # null = packaged foamrbc/chemistry/hemoglobin.yaml
  phi: null                    # null = the mechanism's value (0.2)
  phi_table: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]
  steps_mmHg:
    loading: [40.0, 100.0]     # [PO2 before, PO2 after], mmHg
    unloading: [100.0, 40.0]
  equilibrium: {po2_min_mmHg: 0.0, po2_max_mmHg: 120.0, points: 241}
  times: {first_output_s: 1.0e-7, end_s: 0.1, outputs_per_decade: 20}
  closed_volume: {heme_molm3: 20.8}   # 20.8 mM heme = 5.2 mM tetramer
  solver: {engine: scipy, method: LSODA, rtol: 1.0e-8, atol_molm3: 1.0e-12}
  cross_check: true            # also run Cantera and store the SO2 difference
