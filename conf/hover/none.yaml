# No rigid-rotor hover part (studies select conf/hover/caradonna_tung.yaml with `override /hover: ...`).
chord_over_R: null
n_blades: null
tip_mach: null
pitch_deg: null
wake_models: [free]
stations: []
reference_cp: null
reference_thrust: null
