sweep: hochmuth-tubes-area
description: |
  The hochmuth-tubes study (cases/sweeps/hochmuth-tubes.yaml) with the seed's membrane and the area term
  K = 30 G0 = 1695 Pa (K_a = 0.34 mN/m), which holds the membrane's outer area within ~1 % where the
  seed's solid gains it by thinning.
  docs/validation/area-keeping.md.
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
  membrane.area_modulus_Pa: 1695.0
  membrane.shear_modulus_Pa: 56.5
  membrane.yeoh_C_Pa: 1.883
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
