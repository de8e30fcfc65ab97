scene: bottleneck-camera
description: |
  The seed's camera-vs-ALE comparison: a 3.6 um radius cell in a 4.5 um radius capillary constricted
  to 3 um over 0.5 mm of a 1.5 mm structure, followed by the camera mesh. The seed gives no flow for
  this case; we use its 0.5 mm/s in an 8.5 um section [C].
physics:
  frame: camera
  # where the wall is uniform and the cells move rigidly (within 2e-5 of a translation per step),
  # translate the converged flow with them; a full step every 20 re-checks (docs/validation/solver-cost.md)
  freeze_steady_flow: true
capillary:
  profile: bottleneck
  radius_um: 4.5
  throat_radius_um: 3.0
  throat_start_um: 500
  throat_length_um: 500
  transition_um: 50
  start_um: 0
  end_um: 1500
cells:
  count: 1
  radius_um: 3.6
  mean_position_um: 30
time:
  end_s: 4.0
  # both methods at the same step limit; where the steps are limited by accuracy, not by the outer
  # iterations (the straight parts), 2 ms is within the transits' scatter (docs/validation/solver-cost.md)
  max_dt_s: 0.002
  # in the 3 um throat the squeezed membrane's step alternates from one step to the next above
  # ~0.25 ms steps; a 20 nm local position error per step keeps it marching (6 remeshes to 1.1 s
  # instead of 10, docs/decisions/outer-iterations.md)
  position_tolerance_um: 0.02
mesh:
  # the ring of fluid cells around the membrane moves with it: the start-up's mesh then does not
  # bias the settled shape (L/D within 0.3 % of a fresh mesh's) and needs no settled remesh; the
  # fluid points move by the smoothing's change over each move, so a cell at rest leaves the mesh
  # at rest: none in a straight part
  attached_layer: true
  smoothing: incremental
  # the cytosol placed from the membrane's inner surface by its segments' frames, without memory:
  # it does not wear in the throat and at its exit, 5 remeshes over the whole transit against 14
  # with the ring's cytosol (docs/validation/transits.md)
  cytosol_placement: frames
quality:
  # the settled remesh is there for the bias a sheared ring puts on the shape; with the ring
  # attached there is none to remove
  remesh_settled_above_deg: 0
