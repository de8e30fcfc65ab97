sweep: straight-tube-diameter
description: |
  L/D, U_cell/U_mean and excess resistance of the seed cell against the diameter of a straight tube,
  at two flow rates (Q of 0.5 and 1.0 mm/s in the 8.5 um reference section, the same Q in every
  tube). Diameters 5, 6, 7, 8, 8.5, 9 and 10 um. A seed cell (radius 3.67 um) needs a tube radius of
  at least 3.97 um to start in it (3.67 um plus three 0.1 um gap cells), so it enters the 5, 6 and
  7 um tubes from a 9 um inlet through one 30 um taper (capillary.entrance_radius_um), as the
  narrow-tube experiments' cells enter their glass tubes; 8 um and wider are straight from the start.
  Camera frame over 250 um of capillary, on the transits' 0.7 um mesh; the table's per-section
  columns (@straight) are the means over the tube from 50 um past the start (or past the taper) to
  the end. The 5 um cell at 1.0 mm/s is still shortening at the end (docs/validation/studies.md).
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
  capillary.end_um: -450
  mesh.size_um: 0.7
  time.write_interval_s: 0.02
vary:
  zip:
  - capillary.radius_um:          [2.5, 3.0, 3.5, 4.0, 4.25, 4.5, 5.0]
    capillary.entrance_radius_um: [4.5, 4.5, 4.5, null, null, null, null]
  - flow.mean_velocity_m_s: [5.0e-4, 1.0e-3]
