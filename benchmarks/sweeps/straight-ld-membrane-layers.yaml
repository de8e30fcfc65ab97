sweep: straight-ld-membrane-layers
description: |
  The membrane's discretisation in the straight-ld-sensitivity base case (the seed cell in a straight
  8.5 um tube, 0.5 mm/s, G0 56.5 Pa, C = G0/30, 0.7 um mesh, camera frame over 250 um): 3 (the
  default), 4 and 5 cells across the 200 nm membrane. The settled L/D of each against the default's
  (docs/validation/studies.md).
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
  capillary.radius_um: 4.25
  capillary.start_um: -700
  capillary.end_um: -450
  mesh.size_um: 0.7
  time.write_interval_s: 0.02
vary:
  mesh.membrane_layers: [3, 4, 5]
