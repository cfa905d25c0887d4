# Hingeless uniform blade of the paper's Table 1 (soft in-plane configuration). Nondimensional; the
# meaning of each field is in rotorcore.params.RotorParameters.
omega_v: 0.7            # 1st rotating lag frequency / Omega at theta = 0
omega_w: 1.15           # 1st rotating flap frequency / Omega
omega_phi: 5.0          # 1st rotating torsion frequency / Omega
kA_over_km_sq: 1.5      # (K_A/K_m)^2
km_over_R: 0.025        # K_m / R
km1_over_km2: 0.0       # K_m1 / K_m2 (flat-plate mass distribution)
lock_number: 5.0        # gamma = 3 rho a c R / m
chord_over_R: 0.07853981633974483   # c/R = pi/40 (solidity 0.05 with 2 blades)
cd0: 0.01               # profile drag coefficient
lift_slope: 6.283185307179586       # a = 2 pi per rad
n_blades: 2
structural_coupling: 1.0            # Hodges-Ormiston R (1 = uniform Hodges-Dowell blade)
kinematic_torsion: true             # Hodges-Dowell kinematic torsion kappa = phi' + v'' w'
