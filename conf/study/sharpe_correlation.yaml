# @package _global_
# Correlation of the lag damping with Sharpe's measurements (issue 6). Neither the Sharpe blade properties
# nor the measured damping ship with this repository, and none are invented: supply both, e.g.
#   python -m pipeline +study=sharpe_correlation +sharpe.blade_properties.omega_v=... \
#       +sharpe.blade_properties.omega_w=... sharpe.measured_damping_csv=path/to/sharpe_damping.csv
# Without them the run stops at once (exit status 2) with a message naming what is missing.
defaults:
  - override /aero: panel3d
study_name: sharpe_correlation
parts: [sharpe]
sweep:
  pitch_deg: [0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
  omega_v: null
  n_modes: [0]
  methods: [direct]
  configurations: []
  response_pitch_deg: []
  flutter_modes: []
