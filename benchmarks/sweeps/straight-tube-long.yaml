sweep: straight-tube-long
description: |
  The 5 and 6 um tubes of cases/sweeps/straight-tube-diameter.yaml in a tube 200 um longer
  (capillary.end_um -250 instead of -450: ~380 um of travel), to see whether the entered cells
  settle. The seed cell enters from a 9 um inlet through one 30 um taper; 0.5 and 1.0 mm/s mean
  velocity in the 8.5 um reference section; camera frame, 0.7 um mesh. docs/validation/studies.md.
base: capillary-1
set:
  # the motion this sweep's tables were computed with, not capillary-1's own (the ring, the
  # frames and the relaxation, docs/decisions/mesh-motion.md)
  mesh.attached_layer: false
  mesh.smoothing: total
  mesh.cytosol_placement: smoothing
  mesh.relax_above_deg: 0
  quality.remesh_settled_above_deg: 10
  capillary.profile: constant
  capillary.transition_um: 30
  capillary.start_um: -700
  capillary.end_um: -250
  capillary.entrance_radius_um: 4.5
  mesh.size_um: 0.7
  time.write_interval_s: 0.02
vary:
  capillary.radius_um: [2.5, 3.0]
  flow.mean_velocity_m_s: [5.0e-4, 1.0e-3]
