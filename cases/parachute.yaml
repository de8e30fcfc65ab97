scene: parachute
description: |
  The rbcFoam issue's straight-capillary verification: one seed cell (3.67 um radius) carried
  through a straight 8.5 um capillary at the seed's flow rate (0.5 mm/s mean) until its shape is
  steady, on the full-length mesh (standard ALE). The seed reports L/D = 0.55 and a cell faster
  than the mean plasma velocity.
physics:
  frame: ale
capillary:
  profile: constant
  radius_um: 4.25
  start_um: -15
  end_um: 60
cells:
  count: 1
  mean_position_um: 0
mesh:
  size_um: 0.5
time:
  end_s: 0.04
  dt_s: 0.0001
  max_dt_s: 0.002
  write_interval_s: 0.005
