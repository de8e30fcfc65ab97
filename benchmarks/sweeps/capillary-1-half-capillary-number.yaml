sweep: capillary-1-half-capillary-number
description: |
  capillary-1 at half the seed's capillary number mu U / mu0: the membrane's G0 doubled (113 Pa,
  C = G0/30), the flow as stated (0.5 mm/s). In Stokes flow this is the same shape as half the
  flow rate at the seed's G0 (checked in the straight tube: 0.5449 against 0.5454,
  cases/sweeps/straight-ld-sensitivity.yaml), in half the simulated time. The question: do the
  seed's three L/D figures (0.55 / 1.0 / 1.75 in 8.5 / 6.5 / 5.5 um) follow from it?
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
  zip:
    membrane.shear_modulus_Pa: [113.0]
    membrane.yeoh_C_Pa: [3.767]
