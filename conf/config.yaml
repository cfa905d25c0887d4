# Primary config of `python -m pipeline`. Select a study with +study=NAME (conf/study/NAME.yaml).
# The schema (pipeline/config.py) comes first, so every group file and override below is type-checked and
# unknown keys are rejected.
defaults:
  - schema
  - rotor: hingeless
  - aero: strip2d
  - wake: prescribed   # the free wake of the rigid blade is not a valid frozen wake for the deflected one (see docs/VALIDATION.md)
  - structure: galerkin
  - mrom: default
  - hover: none
  - solver: default
  - sweep: default
  - cluster: local
  - _self_

study_name: default

paths:
  # Everything the pipeline writes goes below this folder (relative to the working directory):
  # cache/ (stage artifacts, never deleted by DVC), studies/<study>/ (tables, figures, report), hydra/ (logs).
  root: outputs

hydra:
  run:
    dir: ${paths.root}/hydra/${study_name}/${now:%Y-%m-%d_%H-%M-%S}
  job:
    name: pipeline
    chdir: false
