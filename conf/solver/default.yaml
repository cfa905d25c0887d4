equilibrium_tol: 1.0e-10      # Newton residual norm
equilibrium_max_iter: 50
continuation_step_deg: 2.0    # collective steps of the continuation from theta = 0 if a direct Newton fails
dpsi_deg: 5.0                 # azimuth step of the time response (and of the discrete 3-D model)
response_revolutions: 10.0    # length of the time response
response_perturbation: 0.1    # initial perturbation, as a fraction of the equilibrium deflection q0
flutter_n_scan: 8             # pitch samples of the flutter-onset bracket scan
