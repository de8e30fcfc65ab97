sweep: capillary-1-work-precision
description: |
  Work against precision on a constricted stretch of capillary-1: the seed cell from -70 um
  through the 6.5 um minimum (50 um) and the 7.5 um maximum (85 um), the window stopping at
  130 um, over mesh levels 0.7, 0.5 and 0.35 um and step limits 2, 1 and 0.5 ms. The errors of
  each case are measured against the finest (0.35 um, 0.5 ms) by benchmarks/capillary_work_precision.py.
base: capillary-1
set:
  # the motion this sweep's tables were computed with, not capillary-1's own (the ring, the
  # frames and the relaxation, docs/decisions/mesh-motion.md)
  mesh.attached_layer: false
  mesh.smoothing: total
  mesh.cytosol_placement: smoothing
  mesh.relax_above_deg: 0
  quality.remesh_settled_above_deg: 10
  capillary.start_um: -100
  capillary.end_um: 130
  cells.mean_position_um: -70
  time.write_interval_s: 0.02
vary:
  zip:
    # the finest first: it takes longest
    mesh.size_um: [0.35, 0.5, 0.5, 0.7, 0.7, 0.7]
    time.max_dt_s: [0.0005, 0.0005, 0.001, 0.0005, 0.001, 0.002]
