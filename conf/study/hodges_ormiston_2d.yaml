# @package _global_
# The three blade configurations with 2-D quasi-steady strip aerodynamics, collective 0-15 deg:
# soft in-plane (paper Figs 5-7), stiff in-plane (Fig 8) and the omega_v = 1.2 / omega_phi = 2.5 blade of
# Figs 9-16 (time responses at 11 and 13 deg). All 2-D tables and figures.
study_name: hodges_ormiston_2d
sweep:
  pitch_deg: [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0]
  omega_v: null
  n_modes: [0]
  methods: [direct]
  configurations:
    - {label: soft_inplane, omega_v: 0.7, omega_w: 1.15, omega_phi: 5.0}
    - {label: stiff_inplane, omega_v: 1.5, omega_w: 1.15, omega_phi: 5.0}
    - {label: flutter_case, omega_v: 1.2, omega_w: 1.15, omega_phi: 2.5}
  response_pitch_deg: [11.0, 13.0]
  flutter_modes: [lag, flap, torsion]
