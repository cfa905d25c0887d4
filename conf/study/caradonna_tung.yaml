# @package _global_
# Caradonna-Tung rigid rotor in hover with the 3-D panel model (issue 4 item 6; paper Figs 2-4): chordwise Cp
# at the five measured stations against Table 17 of NASA TM-81232 (theta = 8 deg, 1250 rpm, M_tip = 0.439),
# spanwise loading, C_T / C_Q and the wake geometry, with the free and the prescribed wake, each with and
# without Prandtl-Glauert. The rotor is in conf/hover/caradonna_tung.yaml.
defaults:
  - override /aero: panel3d
  - override /hover: caradonna_tung
study_name: caradonna_tung
parts: [hover]
sweep:
  pitch_deg: [8.0]
  omega_v: null
  n_modes: [0]
  methods: [direct]
  configurations: []
  response_pitch_deg: []
  flutter_modes: []
