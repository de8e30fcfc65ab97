sweep: narrow-tube-history
description: |
  Does the settled shape in a narrow tube depend on how the cell entered it? The Evans-Fung cell
  (seed membrane, 1.0 mPa s medium, 0.5 mm/s mean in the tube) carried into a 6.6 um tube two ways:
  straight from a 9 um inlet through a 30 um taper (the narrow-tubes study's case), and first
  squeezed through 20 um of a 5 um tube (squeeze-then-6.6um.csv: 9 um to x = -632, 5 um on
  [-612, -592], 6.6 um from -577 um on), where it elongates to L ~ 9 um before it enters the 6.6 um
  tube. Compare the settled cell_length_m (docs/validation/narrow-tubes.md).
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
  capillary.radius_um: 3.3
  capillary.transition_um: 30
  capillary.start_um: -700
  cells.shape: evans-fung
  fluid.plasma_viscosity_Pa_s: 1.0e-3
  flow.reference_diameter_um: 6.6
  mesh.size_um: 0.7
  time.end_s: 3.0
  time.write_interval_s: 0.02
vary:
  zip:
    capillary.profile:            [constant, table]
    capillary.entrance_radius_um: [4.5,      null]
    capillary.table:              [invivo-8.5um.csv, squeeze-then-6.6um.csv]
    capillary.end_um:             [-520,     -440]
