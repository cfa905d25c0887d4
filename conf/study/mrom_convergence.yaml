# @package _global_
# MROM convergence (issue 5): prescribed harmonic pitch (first torsion mode) and plunge (first flap mode) at
# 0.5, 1 and 2 per rev through the linearised 3-D panel model of the soft in-plane blade at three
# collectives, direct wake vs MROM with 4, 8, 20 and 40 wake modes, with and without static correction:
# mrom_error.csv (relative error of the potential-dependent generalised aerodynamic force), the error vs mode
# count and the wake multiplier spectrum against the unit circle. The balanced-truncation wake (method
# balanced) and the band-limited balanced wake of each equilibrium (method band_balanced, band
# mrom.band_per_rev) are compared the same way. The roots of each model come along.
defaults:
  - override /aero: panel3d
study_name: mrom_convergence
parts: [mrom_convergence]
mrom_convergence:
  motions: [pitch, plunge]
  frequencies_per_rev: [0.5, 1.0, 2.0]
  static_corrections: [true, false]
sweep:
  pitch_deg: [4.0, 8.0, 12.0]
  omega_v: null
  n_modes: [4, 8, 20, 40]
  methods: [direct, mrom, balanced, band_balanced]
  configurations: []
  response_pitch_deg: []
  flutter_modes: []
