# Landgrebe prescribed hover wake iterated on C_T (fast: a few seconds at the default panels).
kind: prescribed
revolutions: 2.0
core_radius_over_chord: 0.05  # not read
relaxation: 0.5               # not read
near_wake_blend_deg: 30.0
last_row_decay: 1.0e-3
free_wake_iterations: 12      # not read by the prescribed wake
