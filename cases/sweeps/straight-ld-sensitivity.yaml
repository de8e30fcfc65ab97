sweep: straight-ld-sensitivity
description: |
  Why L/D in the straight 8.5 um capillary differs from the seed's 0.55: the seed cell's settled
  L/D against one input at a time, about capillary-1's straight part (0.5 mm/s, G0 56.5 Pa with
  C = G0/30, h0 200 nm, cytosol 8 mPa s, 0.7 um mesh). Flow rate 0.25 / 1.0 mm/s; G0 x 0.5 and x 2
  (C kept at G0/30); a thicker membrane at the same in-plane modulus mu0 = G0 h0 (h0 300 nm,
  G0 37.67 Pa: bending x 2.25); the Evans-Fung cell; cytosol 4 mPa s; a 0.5 um mesh. In Stokes
  flow the plasma viscosity enters only through mu U / mu0 (with the viscosity ratio), which the
  flow-rate cases span. Camera frame over 250 um of straight tube: the shape settles, the mesh
  is renewed where it has (quality.remesh_settled_above_deg) and the shape settles again on it;
  the table's L_D is the last step's.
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
  zip:
    flow.mean_velocity_m_s:         [5.0e-4, 2.5e-4, 1.0e-3, 5.0e-4, 5.0e-4, 5.0e-4, 5.0e-4, 5.0e-4, 5.0e-4]
    membrane.shear_modulus_Pa:      [56.5,   56.5,   56.5,   28.25,  113.0,  37.67,  56.5,   56.5,   56.5]
    membrane.yeoh_C_Pa:             [1.883,  1.883,  1.883,  0.9417, 3.767,  1.256,  1.883,  1.883,  1.883]
    membrane.thickness_um:          [0.2,    0.2,    0.2,    0.2,    0.2,    0.3,    0.2,    0.2,    0.2]
    cells.shape:                    [seed,   seed,   seed,   seed,   seed,   seed,   evans-fung, seed, seed]
    fluid.cytosol_viscosity_Pa_s:   [8.0e-3, 8.0e-3, 8.0e-3, 8.0e-3, 8.0e-3, 8.0e-3, 8.0e-3, 4.0e-3, 8.0e-3]
    mesh.size_um:                   [0.7,    0.7,    0.7,    0.7,    0.7,    0.7,    0.7,    0.7,    0.5]
