# @package _global_
# Smoke study: a few collective pitches of the soft in-plane blade with 2-D strip aerodynamics, one time
# response and the lag-mode flutter search. Finishes in well under a minute; CI reproduces it with DVC.
study_name: smoke
sweep:
  pitch_deg: [0.0, 4.0, 8.0]
  omega_v: null
  n_modes: [0]
  methods: [direct]
  configurations: []
  response_pitch_deg: [8.0]
  flutter_modes: [lag]
