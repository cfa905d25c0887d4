# In-process, one task after the other (tests and debugging; pdb works).
kind: sync
n_workers: 1
progress: false
