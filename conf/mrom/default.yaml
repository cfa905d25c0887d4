# Wake-eigenmode reduced-order model (panel model only). The mode counts are the sweep axis sweep.n_modes.
static_correction: true
