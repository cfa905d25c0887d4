# Free wake of the panel model (read only with aero=panel3d). THEORY.md section 7 item 9.
kind: free
revolutions: 2.0
core_radius_over_chord: 0.05
relaxation: 0.5
near_wake_blend_deg: 30.0
last_row_decay: 1.0e-4
free_wake_iterations: 20
