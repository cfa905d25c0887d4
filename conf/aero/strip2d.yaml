# 2-D quasi-steady Greenberg strip theory with uniform momentum inflow (rotorcore.aero.strip.StripTheory).
# The panel and wake stages are skipped with this model.
model: strip2d
