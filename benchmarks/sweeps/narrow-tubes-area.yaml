sweep: narrow-tubes-area
description: |
  The narrow-tubes study (cases/sweeps/narrow-tubes.yaml) with the seed's membrane and the area term
  K = 30 G0 = 1695 Pa (K_a = 0.34 mN/m), which holds the membrane's outer area within ~1 % where the
  seed's solid gains it by thinning; 0.5, 2 and 8 mm/s (the 8 mm/s cases take minutes with the term;
  the 4.7 um one with the seed's solid did not finish in hours).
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
  capillary.entrance_radius_um: 4.5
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
  - capillary.radius_um:        [3.3, 2.35]
    flow.reference_diameter_um: [6.6, 4.7]
  - flow.mean_velocity_m_s: [5.0e-4, 2.0e-3, 8.0e-3]
    time.dt_s:              [1.0e-4, 2.5e-5, 6.25e-6]
    time.max_dt_s:          [1.0e-3, 2.5e-4, 6.25e-5]
    time.write_interval_s:  [0.02,   0.005,  0.00125]
    time.end_s:             [3.0,    0.75,   0.1875]
