# @package _global_
# Correlation of the first lag mode's damping with measured lag damping (paper Fig. 17: Sharpe 1986, blade
# set 2, a stiff in-plane hingeless rotor), 3-D panel model against 2-D strip theory. Neither the Sharpe blade
# properties nor the measured damping ship with this repository, and none are invented: supply both, e.g.
#   python -m pipeline +study=sharpe_correlation +sharpe.blade_properties.omega_v=1.5 \
#       +sharpe.blade_properties.omega_w=1.15 +sharpe.blade_properties.lock_number=5.0 \
#       sharpe.measured_damping_csv=path/to/sharpe_damping.csv
# (blade_properties: any fields of conf/rotor/hingeless.yaml, laid over it; the CSV: columns pitch_deg [deg]
# and lag_damping [-Re(s)/Omega per rev, + = stable] -- or decay_rate_per_s [1/s] with sharpe.rotor_speed_rpm --,
# path relative to the working folder). The measured
# pitches are added to sweep.pitch_deg; the report adds sharpe_correlation.csv and sharpe_correlation.png.
# Without the data the run stops at once (exit status 2) with a message naming what is missing.
defaults:
  - override /aero: panel3d
study_name: sharpe_correlation
parts: [sharpe]
sweep:
  pitch_deg: [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0]
  omega_v: null
  n_modes: [0]
  methods: [direct]
  configurations: []
  response_pitch_deg: []
  flutter_modes: []
  compare_strip2d: true
