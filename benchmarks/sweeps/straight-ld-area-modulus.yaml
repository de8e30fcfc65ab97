sweep: straight-ld-area-modulus
description: |
  Has the straight-tube L/D converged in the area modulus? The seed cell in the straight 8.5 um
  tube of straight-ld-sensitivity's base (capillary-1's straight part: 0.5 mm/s, G0 56.5 Pa,
  C = G0/30, 0.7 um mesh, 250 um of tube), with the membrane's area term K = 10 and 60 G0
  (K_a 0.11 and 0.68 mN/m). K = 0 is that study's base (L/D 0.6410), K = 30 G0 the straight part of
  the capillary-1-area-modulus transit (0.5712).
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
  capillary.profile: constant
  capillary.radius_um: 4.25
  capillary.start_um: -700
  capillary.end_um: -450
  time.write_interval_s: 0.02
vary:
  membrane.area_modulus_Pa: [565.0, 3390.0]
