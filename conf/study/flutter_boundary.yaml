# @package _global_
# Flutter of the omega_v = 1.2, omega_w = 1.15, omega_phi = 2.5 blade (paper Figs 9-10): aeroelastic roots vs
# collective with the 3-D panel model, direct wake, MROM with 4 and 20 wake eigenmodes (the paper's) and the
# balanced-truncation wake with 4 and 20 states (method balanced, rotorcore.mrom_balanced), and the critical
# collective per method and mode family (bracket on the pitch grid, then Brent on the pitch). The 2-D strip
# roots are computed alongside (compare_strip2d). For the 2-D omega_v sweep of the flutter boundary:
#   python -m pipeline +study=flutter_boundary aero=strip2d "sweep.methods=[direct]" \
#       "sweep.omega_v=[0.7,0.9,1.1,1.2,1.3,1.5]" sweep.compare_strip2d=false
defaults:
  - override /aero: panel3d
study_name: flutter_boundary
rotor:
  omega_v: 1.2
  omega_w: 1.15
  omega_phi: 2.5
sweep:
  pitch_deg: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0]
  omega_v: null
  n_modes: [4, 20]
  methods: [direct, mrom, balanced]
  configurations: []
  response_pitch_deg: []
  flutter_modes: [lag, flap, torsion]
  compare_strip2d: true
