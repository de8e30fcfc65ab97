sweep: straight-tube-diameter
description: |
  L/D, U_cell/U_mean and excess resistance of the seed cell against the diameter of a straight tube,
  at two flow rates (Q of 0.5 and 1.0 mm/s in the 8.5 um reference section). Diameters 8, 8.5, 9
  and 10 um: a seed cell (radius 3.67 um) needs a tube radius of at least 3.97 um to start in a
  straight tube (3.67 um plus three 0.1 um gap cells), so the 5-7.5 um part of the range cannot be
  a straight tube with the seed cell (narrower capillaries are entered by deforming: capillary-1).
  Camera frame over 200 um of tube, on the transits' 0.7 um mesh; the shape settles in ~50 um.
base: capillary-1
set:
  capillary.profile: constant
  capillary.start_um: -700
  capillary.end_um: -450
  mesh.size_um: 0.7
  time.write_interval_s: 0.02
vary:
  capillary.radius_um: [4.0, 4.25, 4.5, 5.0]
  flow.mean_velocity_m_s: [5.0e-4, 1.0e-3]
