# Galerkin basis of uncoupled rotating modes (THEORY.md 2.3): 4 lag + 4 flap + 3 torsion, Gauss quadrature.
n_lag: 4
n_flap: 4
n_torsion: 3
n_gauss: 80
