# @package _global_
# What the blade-velocity terms of the 3-D perturbation loads do to the flutter onset of the omega_v = 1.2 /
# omega_w = 1.15 / omega_phi = 2.5 blade (paper Figs 9-10, onset 11 deg there). The paper's equations as
# printed drop both: Eq. 10 / 14 have no E3 q' in the source strengths (sigma = n . V_b without the blade's
# own velocity) and Eq. 13 has no F_A4 q' in the Bernoulli pressure. THEORY §4.5-4.6 keeps both (the 2-D strip
# theory has both effects). An ablation, not a model choice: only "all" is physically consistent.
#   all        E3 q' and F_A4 q' (the default of every other study; shares its cache with flutter_boundary)
#   source     E3 q' only (the paper's Eq. 13)
#   bernoulli  F_A4 q' only (the paper's Eqs. 10 and 14)
#   none       neither (the paper's Eqs. 10, 13 and 14 as printed)
# The steady equilibrium is the same for all four (one per pitch; equilibrium.csv lists it under each, its
# shared_equilibrium column naming the first). Profile drag is a strip term and keeps its velocity derivatives
# in every variant; the 2-D strip roots are listed under the first configuration.
defaults:
  - override /aero: panel3d
study_name: flutter_velocity_terms
rotor:
  omega_v: 1.2
  omega_w: 1.15
  omega_phi: 2.5
sweep:
  # the pitch grid of flutter_sensitivity (shared cache); above about 12-14 deg a real NACA 0012 blade stalls
  # outboard, so the roots there say where the inviscid trend leads
  pitch_deg: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 17.0, 19.0, 21.0,
              23.0, 25.0]
  omega_v: null
  n_modes: [0]
  methods: [direct]
  configurations:
    - {label: all, blade_velocity: all}
    - {label: source, blade_velocity: source}
    - {label: bernoulli, blade_velocity: bernoulli}
    - {label: none, blade_velocity: none}
  response_pitch_deg: []
  flutter_modes: [lag, flap, torsion]
  compare_strip2d: true
