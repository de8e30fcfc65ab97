sweep: hochmuth-tubes
description: |
  Hochmuth, Marple & Sutera 1970 (Microvasc. Res. 2:409), Fig. 6: single red cells in glass tubes
  of 4.5-10.7 um, cell length against cell velocity (0.03-1.9 mm/s). The Evans-Fung cell in tubes
  of 6.7 um (entered from a 9 um inlet through a 30 um taper), 8.5 and 9.7 um (straight), ~110 um
  of travel, the table's cell_length_m and U_cell_m_s the last step's. Suspending medium 1.0 mPa s
  (the paper's medium is not in any source found, see docs/validation/narrow-tubes.md). Mean
  velocity in the tube 0.2 and 1.0 mm/s, the time steps scaled with 1/U. Two membranes: the seed's
  (mu0 11.3 uN/m) and the optical-tweezers fit of the Evans-Fung cell (mu0 6.83 uN/m), C = G0/30.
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
  capillary.transition_um: 30
  capillary.start_um: -700
  capillary.end_um: -520
  cells.shape: evans-fung
  fluid.plasma_viscosity_Pa_s: 1.0e-3
  mesh.size_um: 0.7
vary:
  zip:
  - capillary.radius_um:          [3.35, 4.25, 4.85]
    capillary.entrance_radius_um: [4.5,  null, null]
    flow.reference_diameter_um:   [6.7,  8.5,  9.7]
  - flow.mean_velocity_m_s: [2.0e-4, 1.0e-3]
    time.dt_s:              [2.5e-4, 5.0e-5]
    time.max_dt_s:          [2.5e-3, 5.0e-4]
    time.write_interval_s:  [0.05,   0.01]
    time.end_s:             [7.5,    1.5]
  - membrane.shear_modulus_Pa: [56.5,  34.15]
    membrane.yeoh_C_Pa:        [1.883, 1.138]
