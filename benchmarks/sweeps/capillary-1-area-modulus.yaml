sweep: capillary-1-area-modulus
description: |
  The capillary-1 transit with the membrane's area-dilation term (membrane.area_modulus_Pa K,
  K_a = K h0) against the seed's solid (K = 0), whose outer area grows by thinning: K = 30 and
  100 G0 (K_a = 0.34 and 1.13 mN/m). Real cells have K_a ~ 0.45 N/m, 4e4 G0 h0, beyond what the
  time stepping affords; the question is whether the transit's L/D, U_cell/U_mean and excess
  resistance have converged in K once the area is kept within 1 %. docs/validation/area-keeping.md.
base: capillary-1
set:
  # the motion this sweep's tables were computed with, not capillary-1's own (the ring, the
  # frames and the relaxation, docs/decisions/mesh-motion.md)
  mesh.attached_layer: false
  mesh.smoothing: total
  mesh.cytosol_placement: smoothing
  mesh.relax_above_deg: 0
  quality.remesh_settled_above_deg: 10
vary:
  membrane.area_modulus_Pa: [0.0, 1695.0, 5650.0]
