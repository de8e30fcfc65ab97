sweep: pries-trains-area
description: |
  The pries-trains and pries-trains-narrow cases at H_D ~ 0.2 with the membrane's area term
  (K = 30 G0 = 1695 Pa, K_a 0.339 mN/m; docs/validation/area-keeping.md), to tabulate the two
  membranes side by side against Pries et al.'s laws. The 8.5 um tube with the term is in
  pries-trains-sensitivity. Tubes of 10 and 12 um (cells at rest), 8.0, 6.6 and 5.0 um (started
  stretched x 1.2, 1.8 and 3.3, as in pries-trains-narrow). docs/validation/periodic-trains.md.
base: train
set:
  physics.freeze_steady_flow: true
  cells.shape: evans-fung
  membrane.area_modulus_Pa: 1695.0
  flow.mean_velocity_m_s: 1.0e-3
  time.end_s: 0.15
  time.dt_s: 5.0e-5
  time.max_dt_s: 5.0e-4
  time.write_interval_s: 0.05
vary:
  zip:
  - capillary.radius_um:        [5.0,    6.0,    4.0,    3.3,    2.5]
    flow.reference_diameter_um: [10.0,   12.0,   8.0,    6.6,    5.0]
    cells.tube_hematocrit:      [0.1183, 0.1177, 0.1219, 0.1283, 0.1433]
    cells.initial_stretch:      [1.0,    1.0,    1.2,    1.8,    3.3]
