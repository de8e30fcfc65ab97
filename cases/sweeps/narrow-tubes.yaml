sweep: narrow-tubes
description: |
  Tomaiuolo et al. 2009 (Soft Matter 5:3736): single red cells in glass tubes of 6.6 and 4.7 um,
  cell length against cell velocity (0.02-1.6 cm/s). The Evans-Fung cell (a real cell's shape,
  7.82 um across) enters each tube from a 9 um inlet through a 30 um taper, travels ~80 um of tube
  and settles; the table's cell_length_m and U_cell_m_s are the last step's. Suspending medium
  1.0 mPa s (an aqueous buffer: the paper's medium is not in any source found, see
  docs/validation/narrow-tubes.md). Mean velocity in the tube 0.5, 2 and 8 mm/s, the time steps
  scaled with 1/U (the same distance per step). Two membranes: the seed's (mu0 11.3 uN/m) and the
  optical-tweezers fit of the Evans-Fung cell (mu0 6.83 uN/m, docs/validation/tweezers.md), both
  with C = G0/30.
base: capillary-1
set:
  # the motion this sweep's tables were computed with, not capillary-1's own (the ring, the
  # frames and the relaxation, docs/decisions/mesh-motion.md)
  mesh.attached_layer: false
  mesh.smoothing: total
  mesh.cytosol_placement: smoothing
  mesh.relax_above_deg: 0
  quality.remesh_settled_above_deg: 10
  physics.freeze_steady_flow: true
  capillary.profile: constant
  capillary.entrance_radius_um: 4.5
  capillary.transition_um: 30
  capillary.start_um: -700
  capillary.end_um: -520
  cells.shape: evans-fung
  fluid.plasma_viscosity_Pa_s: 1.0e-3
  mesh.size_um: 0.7
vary:
  zip:
  - capillary.radius_um:        [3.3, 2.35]
    flow.reference_diameter_um: [6.6, 4.7]
  - flow.mean_velocity_m_s: [5.0e-4, 2.0e-3, 8.0e-3]
    time.dt_s:              [1.0e-4, 2.5e-5, 6.25e-6]
    time.max_dt_s:          [1.0e-3, 2.5e-4, 6.25e-5]
    time.write_interval_s:  [0.02,   0.005,  0.00125]
    time.end_s:             [3.0,    0.75,   0.1875]
  - membrane.shear_modulus_Pa: [56.5,  34.15]
    membrane.yeoh_C_Pa:        [1.883, 1.138]
