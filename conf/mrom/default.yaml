# Reduced wakes (panel model only). The mode / state counts are the sweep axis sweep.n_modes.
static_correction: true
# method band_balanced: balanced truncation between the blade's Kutta inputs and its generalised aerodynamic
# forces with gramians limited to 0..band_per_rev per rev (it covers the first lag, flap and torsion roots of
# the paper's rotors, 0.3-3 per rev, and the mrom_convergence band up to 2 per rev), by Gauss-Legendre
# quadrature on band_nodes nodes (32 and 64 give the same errors to 1e-3).
band_per_rev: 4.0
band_nodes: 32
