# @package _global_
# Time response of the omega_v = 1.2 / omega_phi = 2.5 blade at 11 and 13 deg collective from a 10 %
# perturbation of the equilibrium, 3-D panel model with the direct wake, the MROM with 4 and 20 wake
# eigenmodes (paper Figs 11-16), the balanced-truncation wake with 4 and 20 states, the root-matched wake
# (method root_matched: 4 or 20 balanced directions plus interpolation at every structural root) and the
# band-limited balanced wake of each equilibrium with 4 and 20 states (method band_balanced).
defaults:
  - override /aero: panel3d
study_name: time_response
rotor:
  omega_v: 1.2
  omega_w: 1.15
  omega_phi: 2.5
sweep:
  pitch_deg: [11.0, 13.0]
  omega_v: null
  n_modes: [4, 20]
  methods: [direct, mrom, balanced, root_matched, band_balanced]
  configurations: []
  response_pitch_deg: [11.0, 13.0]
  flutter_modes: []
