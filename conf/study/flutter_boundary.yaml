# @package _global_
# Flutter boundary: critical collective vs lag frequency for the omega_phi = 2.5 blade (paper Figs 9-10
# family). Sweeps pitch x omega_v x wake eigenmode count; 2-D strip model until the panel model lands
# (then: aero=panel3d, methods [direct, mrom], n_modes [4, 20]).
study_name: flutter_boundary
rotor:
  omega_phi: 2.5
sweep:
  pitch_deg: [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0]
  omega_v: [0.7, 0.9, 1.1, 1.2, 1.3, 1.5]
  n_modes: [0]
  methods: [direct]
  configurations: []
  response_pitch_deg: []
  flutter_modes: [lag, flap, torsion]
