# 3-D source/doublet panel model of the blade (paper section 2; rotorcore.aero.panel_aero) with the wake of
# conf/wake/. The perturbation model freezes the equilibrium geometry's influence matrices (paper section 5).
model: panel3d
n_chordwise: 28         # panels around a section (cosine spacing, even)
n_spanwise: 10          # spanwise strips per blade
root_cutout: 0.1        # r/R of the blade root
airfoil: naca0012       # symmetric NACA 00xx (thickness from the name)
phasing: collective     # blade phasing of the perturbation: collective | differential (2 blades)
