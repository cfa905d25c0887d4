"""Aerodynamic models: 2-D quasi-steady strip theory and the 3-D panel (boundary element) method."""
