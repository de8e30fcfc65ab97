scene: poiseuille
description: |
  Empty straight capillary, 8.5 um diameter, the seed's flow rate (0.5 mm/s mean): plasma-only
  Poiseuille flow, solved with stock simpleFoam as a verification of the mesh and boundary conditions.
capillary:
  profile: constant
  radius_um: 4.25
  start_um: 0
  end_um: 40
cells:
  count: 0
mesh:
  size_um: 0.25
