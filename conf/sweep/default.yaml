pitch_deg: [0.0, 4.0, 8.0]
omega_v: null                 # null: each configuration's (or rotor.omega_v)
n_modes: [0]                  # wake eigenmodes kept by the MROM (0 for the direct method)
methods: [direct]
configurations: []            # empty: one configuration, the rotor group
response_pitch_deg: []
flutter_modes: []
response_methods: []          # wake models computed only at response_pitch_deg (besides methods)
