scene: oxygen-7.5
description: |
  The seed's oxygen uptake: five seed cells through a 2 mm capillary, 8.5 um diameter outside,
  constricted over 1 mm to 7.5 um; the wall is permeable for 500 um < x < 1500 um (P_A = 100 mmHg).
physics:
  frame: camera
  species: true
  chemistry: kinetic
  # the flow is steady in the camera frame inside the uniform stretches: solve only the species there
  freeze_steady_flow: true
capillary:
  profile: bottleneck
  radius_um: 4.25
  throat_radius_um: 3.75
  throat_start_um: 500
  throat_length_um: 1000
  transition_um: 50
  start_um: 0
  end_um: 2000
cells:
  count: 5
  shape: seed
  spacing_um: 10
  mean_position_um: 100
oxygen:
  initial_PO2_mmHg: 40
  alveolar_PO2_mmHg: 100
  permeable_start_um: 500
  permeable_end_um: 1500
time:
  end_s: 5.0
