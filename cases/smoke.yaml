scene: smoke
description: |
  Tiny case for CI: one small seed-shaped cell (radius 2 um) in a straight 3 um radius capillary,
  coarse mesh, a few time steps.
capillary:
  profile: constant
  radius_um: 3.0
  start_um: -50
  end_um: 50
cells:
  count: 1
  radius_um: 2.0
  mean_position_um: 0
mesh:
  size_um: 0.6
  upstream_margin_um: 5
  downstream_margin_um: 5
time:
  end_s: 0.0002
  dt_s: 0.0001
  max_dt_s: 0.0001
  write_interval_s: 0.0002
