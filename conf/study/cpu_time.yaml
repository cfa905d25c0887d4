# @package _global_
# CPU time of the time-response case (omega_v 1.2, omega_phi 2.5, 11 deg, 10 revolutions) with the direct
# wake, the MROM with 20 and with 4 wake modes (paper Table 2), the balanced wake with 20 and 4 states, the
# root-matched wake on 20 and 4 balanced directions and the band-limited balanced wake with 20 and 4 states
# (its basis is the band_basis stage's row):
# cpu_time.csv gives the CPU seconds per stage and method, ratio_to_direct, and the time march alone
# (march_cpu_s, march_ratio_to_direct). For ratios measured in one run, keep BLAS at one thread
# (cluster.blas_threads: 1, the default).
defaults:
  - override /aero: panel3d
study_name: cpu_time
rotor:
  omega_v: 1.2
  omega_w: 1.15
  omega_phi: 2.5
sweep:
  pitch_deg: [11.0]
  omega_v: null
  n_modes: [4, 20]
  methods: [direct, mrom, balanced, root_matched, band_balanced]
  configurations: []
  response_pitch_deg: [11.0]
  flutter_modes: []
