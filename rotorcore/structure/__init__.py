"""Structural model of the uniform hingeless blade: rotating mode shapes and the Hodges-Dowell beam."""
