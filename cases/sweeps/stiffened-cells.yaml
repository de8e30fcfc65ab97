sweep: stiffened-cells
description: |
  Healthy against stiffened red cells through the in-vivo-like capillary-1 profile (8.5 um with
  6.5 and 5.5 um minima): membrane shear modulus G0 x 1, 3 and 10 (56.5, 169.5, 565 Pa), the Yeoh
  constant C kept at G0/30 as in the seed. Per section of R(x): L/D, U_cell/U_mean and excess
  resistance; the transits' 0.7 um mesh.
base: capillary-1
set:
  # the motion this sweep's tables were computed with, not capillary-1's own (the ring, the
  # frames and the relaxation, docs/decisions/mesh-motion.md)
  mesh.attached_layer: false
  mesh.smoothing: total
  mesh.cytosol_placement: smoothing
  mesh.relax_above_deg: 0
  quality.remesh_settled_above_deg: 10
  mesh.size_um: 0.7
  time.write_interval_s: 0.02
vary:
  zip:
    membrane.shear_modulus_Pa: [56.5, 169.5, 565.0]
    membrane.yeoh_C_Pa: [1.883, 5.65, 18.83]
