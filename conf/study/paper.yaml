# @package _global_
# Everything the paper shows that the available models can compute. Today: the 2-D strip-theory
# counterparts of Figs 5-16 (equilibrium, lag damping of the stiff in-plane rotor, eigenvalues of the
# omega_v = 1.2 / omega_phi = 2.5 blade, time responses at 11 and 13 deg). The 3-D panel/MROM curves and the
# CPU table (Table 2) join when aero=panel3d exists.
study_name: paper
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
