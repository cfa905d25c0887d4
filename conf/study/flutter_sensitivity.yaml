# @package _global_
# Sensitivity of the flutter onset of the omega_v = 1.2 / omega_w = 1.15 / omega_phi = 2.5 blade (paper Figs
# 9-10, onset 11 deg there) to the Hodges-Ormiston structural coupling R, which the paper does not state
# (THEORY §3.3 and §7.1): lag, flap and torsion roots vs collective with the 3-D panel model (direct wake) and
# 2-D strip theory, and the critical collective per R. R = 1 (the uniform Hodges-Dowell blade) is the
# default of every other study, so that configuration shares its cache with flutter_boundary.
# For the other blade phasing add aero.phasing=differential.
defaults:
  - override /aero: panel3d
study_name: flutter_sensitivity
rotor:
  omega_v: 1.2
  omega_w: 1.15
  omega_phi: 2.5
sweep:
  # 1-15 deg as flutter_boundary, then on to 25 deg: the 3-D onset of the uniform blade (R = 1) lies near 21 deg.
  # Above about 12-14 deg a real NACA 0012 blade stalls outboard; the potential-flow roots there say where
  # the inviscid trend leads, not what a rotor would do.
  pitch_deg: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 17.0, 19.0, 21.0,
              23.0, 25.0]
  omega_v: null
  n_modes: [0]
  methods: [direct]
  configurations:
    - {label: R0, structural_coupling: 0.0}
    - {label: R0.25, structural_coupling: 0.25}
    - {label: R0.5, structural_coupling: 0.5}
    - {label: R0.75, structural_coupling: 0.75}
    - {label: R1, structural_coupling: 1.0}
  response_pitch_deg: []
  flutter_modes: [lag, flap, torsion]
  compare_strip2d: true
