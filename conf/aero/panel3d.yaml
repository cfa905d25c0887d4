# 3-D source/doublet panel model of the blade with a free wake (paper section 2; not available yet).
model: panel3d
n_chordwise: 28         # chordwise panels per blade (cosine spacing)
n_spanwise: 10          # spanwise panels per blade (tip-clustered)
root_cutout: 0.1        # r/R of the blade root
airfoil: naca0012
