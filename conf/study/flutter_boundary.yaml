# @package _global_
# Flutter boundary of the omega_w = 1.15, omega_phi = 2.5 blade (paper Figs 9-10 at omega_v = 1.2): aeroelastic
# roots vs collective with the 3-D panel model, direct wake and the paper's MROM with 4 and 20 wake eigenmodes,
# swept over the lag frequency omega_v, and the critical collective per omega_v, method and mode family
# (bracket on the pitch grid, then Brent on the pitch). The 2-D strip roots are computed alongside
# (compare_strip2d). The grid is 0 deg to 15 deg in 1 deg steps, then 2 deg steps to 25 deg: at the paper's
# omega_v = 1.2 this model's lag onset is 21.4 deg (the paper's 11 deg), and it falls with omega_v.
# About 10 min cold on 2 cores (9:56 measured 2026-12-24). Add the balanced-truncation wake with "sweep.methods=[direct,mrom,balanced]".
# For the 2-D flutter boundary alone:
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
  pitch_deg: [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0,
              17.0, 19.0, 21.0, 23.0, 25.0]
  omega_v: [1.2, 1.3, 1.4, 1.5]
  n_modes: [4, 20]
  methods: [direct, mrom]
  configurations: []
  response_pitch_deg: []
  flutter_modes: [lag, flap, torsion]
  compare_strip2d: true
