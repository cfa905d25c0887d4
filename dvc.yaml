# One DVC stage per study: `dvc repro smoke` (or any study name below).
# The pipeline's own stage cache (outputs/cache) is not a DVC out, so DVC removing the outs before a
# re-run costs only the report; the physics comes back from the cache. Keep the outs in line with
# pipeline.report.TABLES, pipeline.figures.FIGURES and (hover / MROM-convergence studies)
# pipeline.hover_report and pipeline.mrom_report.
# sharpe_correlation has no outs: without the Sharpe blade data and measured damping (not shipped) it
# stops with a message naming what to supply.
stages:
  smoke:
    cmd: python -m pipeline +study=smoke
    deps:
      - rotorcore
      - pipeline
      - conf/config.yaml
      - conf/rotor
      - conf/aero
      - conf/wake
      - conf/structure
      - conf/mrom
      - conf/hover
      - conf/solver
      - conf/sweep
      - conf/cluster
      - conf/study/smoke.yaml
    params:
      - conf/study/smoke.yaml:
          - study_name
          - sweep
    outs:
      - outputs/studies/smoke/equilibrium.csv
      - outputs/studies/smoke/eigenvalues.csv
      - outputs/studies/smoke/flutter_boundary.csv
      - outputs/studies/smoke/time_response.csv
      - outputs/studies/smoke/cpu_time.csv
      - outputs/studies/smoke/response_fit.csv
      - outputs/studies/smoke/reduced_wake_error.csv
      - outputs/studies/smoke/tip_deflections.png
      - outputs/studies/smoke/lag_damping.png
      - outputs/studies/smoke/eigenvalues_vs_pitch.png
      - outputs/studies/smoke/root_locus.png
      - outputs/studies/smoke/mode_composition.png
      - outputs/studies/smoke/time_response.png
      - outputs/studies/smoke/flutter_boundary.png
      - outputs/studies/smoke/report.md
      - outputs/studies/smoke/report.stamp.json
      - outputs/studies/smoke/manifest.json:
          cache: false
    metrics:
      - outputs/studies/smoke/metrics.json:
          cache: false
  hodges_ormiston_2d:
    cmd: python -m pipeline +study=hodges_ormiston_2d
    deps:
      - rotorcore
      - pipeline
      - conf/config.yaml
      - conf/rotor
      - conf/aero
      - conf/wake
      - conf/structure
      - conf/mrom
      - conf/hover
      - conf/solver
      - conf/sweep
      - conf/cluster
      - conf/study/hodges_ormiston_2d.yaml
    params:
      - conf/study/hodges_ormiston_2d.yaml:
          - study_name
          - sweep
    outs:
      - outputs/studies/hodges_ormiston_2d/equilibrium.csv
      - outputs/studies/hodges_ormiston_2d/eigenvalues.csv
      - outputs/studies/hodges_ormiston_2d/flutter_boundary.csv
      - outputs/studies/hodges_ormiston_2d/time_response.csv
      - outputs/studies/hodges_ormiston_2d/cpu_time.csv
      - outputs/studies/hodges_ormiston_2d/response_fit.csv
      - outputs/studies/hodges_ormiston_2d/reduced_wake_error.csv
      - outputs/studies/hodges_ormiston_2d/tip_deflections.png
      - outputs/studies/hodges_ormiston_2d/lag_damping.png
      - outputs/studies/hodges_ormiston_2d/eigenvalues_vs_pitch.png
      - outputs/studies/hodges_ormiston_2d/root_locus.png
      - outputs/studies/hodges_ormiston_2d/mode_composition.png
      - outputs/studies/hodges_ormiston_2d/time_response.png
      - outputs/studies/hodges_ormiston_2d/flutter_boundary.png
      - outputs/studies/hodges_ormiston_2d/report.md
      - outputs/studies/hodges_ormiston_2d/report.stamp.json
      - outputs/studies/hodges_ormiston_2d/manifest.json:
          cache: false
    metrics:
      - outputs/studies/hodges_ormiston_2d/metrics.json:
          cache: false
  caradonna_tung:
    cmd: python -m pipeline +study=caradonna_tung
    deps:
      - rotorcore
      - pipeline
      - conf/config.yaml
      - conf/rotor
      - conf/aero
      - conf/wake
      - conf/structure
      - conf/mrom
      - conf/hover
      - conf/solver
      - conf/sweep
      - conf/cluster
      - conf/study/caradonna_tung.yaml
    params:
      - conf/study/caradonna_tung.yaml:
          - study_name
          - parts
          - sweep
    outs:
      - outputs/studies/caradonna_tung/equilibrium.csv
      - outputs/studies/caradonna_tung/eigenvalues.csv
      - outputs/studies/caradonna_tung/flutter_boundary.csv
      - outputs/studies/caradonna_tung/time_response.csv
      - outputs/studies/caradonna_tung/cpu_time.csv
      - outputs/studies/caradonna_tung/response_fit.csv
      - outputs/studies/caradonna_tung/reduced_wake_error.csv
      - outputs/studies/caradonna_tung/tip_deflections.png
      - outputs/studies/caradonna_tung/lag_damping.png
      - outputs/studies/caradonna_tung/eigenvalues_vs_pitch.png
      - outputs/studies/caradonna_tung/root_locus.png
      - outputs/studies/caradonna_tung/mode_composition.png
      - outputs/studies/caradonna_tung/time_response.png
      - outputs/studies/caradonna_tung/flutter_boundary.png
      - outputs/studies/caradonna_tung/pressure.csv
      - outputs/studies/caradonna_tung/sectional_loads.csv
      - outputs/studies/caradonna_tung/thrust.csv
      - outputs/studies/caradonna_tung/wake_geometry.csv
      - outputs/studies/caradonna_tung/pressure_error.csv
      - outputs/studies/caradonna_tung/cp_r068_r080.png
      - outputs/studies/caradonna_tung/cp_stations.png
      - outputs/studies/caradonna_tung/spanwise_loading.png
      - outputs/studies/caradonna_tung/thrust_vs_collective.png
      - outputs/studies/caradonna_tung/wake_geometry.png
      - outputs/studies/caradonna_tung/report.md
      - outputs/studies/caradonna_tung/report.stamp.json
      - outputs/studies/caradonna_tung/manifest.json:
          cache: false
    metrics:
      - outputs/studies/caradonna_tung/metrics.json:
          cache: false
  equilibrium_soft_inplane:
    cmd: python -m pipeline +study=equilibrium_soft_inplane
    deps:
      - rotorcore
      - pipeline
      - conf/config.yaml
      - conf/rotor
      - conf/aero
      - conf/wake
      - conf/structure
      - conf/mrom
      - conf/hover
      - conf/solver
      - conf/sweep
      - conf/cluster
      - conf/study/equilibrium_soft_inplane.yaml
    params:
      - conf/study/equilibrium_soft_inplane.yaml:
          - study_name
          - rotor
          - sweep
    outs:
      - outputs/studies/equilibrium_soft_inplane/equilibrium.csv
      - outputs/studies/equilibrium_soft_inplane/eigenvalues.csv
      - outputs/studies/equilibrium_soft_inplane/flutter_boundary.csv
      - outputs/studies/equilibrium_soft_inplane/time_response.csv
      - outputs/studies/equilibrium_soft_inplane/cpu_time.csv
      - outputs/studies/equilibrium_soft_inplane/response_fit.csv
      - outputs/studies/equilibrium_soft_inplane/reduced_wake_error.csv
      - outputs/studies/equilibrium_soft_inplane/tip_deflections.png
      - outputs/studies/equilibrium_soft_inplane/lag_damping.png
      - outputs/studies/equilibrium_soft_inplane/eigenvalues_vs_pitch.png
      - outputs/studies/equilibrium_soft_inplane/root_locus.png
      - outputs/studies/equilibrium_soft_inplane/mode_composition.png
      - outputs/studies/equilibrium_soft_inplane/time_response.png
      - outputs/studies/equilibrium_soft_inplane/flutter_boundary.png
      - outputs/studies/equilibrium_soft_inplane/report.md
      - outputs/studies/equilibrium_soft_inplane/report.stamp.json
      - outputs/studies/equilibrium_soft_inplane/manifest.json:
          cache: false
    metrics:
      - outputs/studies/equilibrium_soft_inplane/metrics.json:
          cache: false
  lag_damping_stiff_inplane:
    cmd: python -m pipeline +study=lag_damping_stiff_inplane
    deps:
      - rotorcore
      - pipeline
      - conf/config.yaml
      - conf/rotor
      - conf/aero
      - conf/wake
      - conf/structure
      - conf/mrom
      - conf/hover
      - conf/solver
      - conf/sweep
      - conf/cluster
      - conf/study/lag_damping_stiff_inplane.yaml
    params:
      - conf/study/lag_damping_stiff_inplane.yaml:
          - study_name
          - rotor
          - sweep
    outs:
      - outputs/studies/lag_damping_stiff_inplane/equilibrium.csv
      - outputs/studies/lag_damping_stiff_inplane/eigenvalues.csv
      - outputs/studies/lag_damping_stiff_inplane/flutter_boundary.csv
      - outputs/studies/lag_damping_stiff_inplane/time_response.csv
      - outputs/studies/lag_damping_stiff_inplane/cpu_time.csv
      - outputs/studies/lag_damping_stiff_inplane/response_fit.csv
      - outputs/studies/lag_damping_stiff_inplane/reduced_wake_error.csv
      - outputs/studies/lag_damping_stiff_inplane/attribution.csv
      - outputs/studies/lag_damping_stiff_inplane/attribution.png
      - outputs/studies/lag_damping_stiff_inplane/tip_deflections.png
      - outputs/studies/lag_damping_stiff_inplane/lag_damping.png
      - outputs/studies/lag_damping_stiff_inplane/eigenvalues_vs_pitch.png
      - outputs/studies/lag_damping_stiff_inplane/root_locus.png
      - outputs/studies/lag_damping_stiff_inplane/mode_composition.png
      - outputs/studies/lag_damping_stiff_inplane/time_response.png
      - outputs/studies/lag_damping_stiff_inplane/flutter_boundary.png
      - outputs/studies/lag_damping_stiff_inplane/report.md
      - outputs/studies/lag_damping_stiff_inplane/report.stamp.json
      - outputs/studies/lag_damping_stiff_inplane/manifest.json:
          cache: false
    metrics:
      - outputs/studies/lag_damping_stiff_inplane/metrics.json:
          cache: false
  flutter_boundary:
    cmd: python -m pipeline +study=flutter_boundary
    deps:
      - rotorcore
      - pipeline
      - conf/config.yaml
      - conf/rotor
      - conf/aero
      - conf/wake
      - conf/structure
      - conf/mrom
      - conf/hover
      - conf/solver
      - conf/sweep
      - conf/cluster
      - conf/study/flutter_boundary.yaml
    params:
      - conf/study/flutter_boundary.yaml:
          - study_name
          - rotor
          - sweep
    outs:
      - outputs/studies/flutter_boundary/equilibrium.csv
      - outputs/studies/flutter_boundary/eigenvalues.csv
      - outputs/studies/flutter_boundary/flutter_boundary.csv
      - outputs/studies/flutter_boundary/time_response.csv
      - outputs/studies/flutter_boundary/cpu_time.csv
      - outputs/studies/flutter_boundary/response_fit.csv
      - outputs/studies/flutter_boundary/reduced_wake_error.csv
      - outputs/studies/flutter_boundary/tip_deflections.png
      - outputs/studies/flutter_boundary/lag_damping.png
      - outputs/studies/flutter_boundary/eigenvalues_vs_pitch.png
      - outputs/studies/flutter_boundary/root_locus.png
      - outputs/studies/flutter_boundary/mode_composition.png
      - outputs/studies/flutter_boundary/time_response.png
      - outputs/studies/flutter_boundary/flutter_boundary.png
      - outputs/studies/flutter_boundary/report.md
      - outputs/studies/flutter_boundary/report.stamp.json
      - outputs/studies/flutter_boundary/manifest.json:
          cache: false
    metrics:
      - outputs/studies/flutter_boundary/metrics.json:
          cache: false
  flutter_sensitivity:
    cmd: python -m pipeline +study=flutter_sensitivity
    deps:
      - rotorcore
      - pipeline
      - conf/config.yaml
      - conf/rotor
      - conf/aero
      - conf/wake
      - conf/structure
      - conf/mrom
      - conf/hover
      - conf/solver
      - conf/sweep
      - conf/cluster
      - conf/study/flutter_sensitivity.yaml
    params:
      - conf/study/flutter_sensitivity.yaml:
          - study_name
          - rotor
          - sweep
    outs:
      - outputs/studies/flutter_sensitivity/equilibrium.csv
      - outputs/studies/flutter_sensitivity/eigenvalues.csv
      - outputs/studies/flutter_sensitivity/flutter_boundary.csv
      - outputs/studies/flutter_sensitivity/time_response.csv
      - outputs/studies/flutter_sensitivity/cpu_time.csv
      - outputs/studies/flutter_sensitivity/response_fit.csv
      - outputs/studies/flutter_sensitivity/reduced_wake_error.csv
      - outputs/studies/flutter_sensitivity/tip_deflections.png
      - outputs/studies/flutter_sensitivity/lag_damping.png
      - outputs/studies/flutter_sensitivity/eigenvalues_vs_pitch.png
      - outputs/studies/flutter_sensitivity/root_locus.png
      - outputs/studies/flutter_sensitivity/mode_composition.png
      - outputs/studies/flutter_sensitivity/time_response.png
      - outputs/studies/flutter_sensitivity/flutter_boundary.png
      - outputs/studies/flutter_sensitivity/report.md
      - outputs/studies/flutter_sensitivity/report.stamp.json
      - outputs/studies/flutter_sensitivity/manifest.json:
          cache: false
    metrics:
      - outputs/studies/flutter_sensitivity/metrics.json:
          cache: false
  flutter_velocity_terms:
    cmd: python -m pipeline +study=flutter_velocity_terms
    deps:
      - rotorcore
      - pipeline
      - conf/config.yaml
      - conf/rotor
      - conf/aero
      - conf/wake
      - conf/structure
      - conf/mrom
      - conf/hover
      - conf/solver
      - conf/sweep
      - conf/cluster
      - conf/study/flutter_velocity_terms.yaml
    params:
      - conf/study/flutter_velocity_terms.yaml:
          - study_name
          - rotor
          - sweep
    outs:
      - outputs/studies/flutter_velocity_terms/equilibrium.csv
      - outputs/studies/flutter_velocity_terms/eigenvalues.csv
      - outputs/studies/flutter_velocity_terms/flutter_boundary.csv
      - outputs/studies/flutter_velocity_terms/time_response.csv
      - outputs/studies/flutter_velocity_terms/cpu_time.csv
      - outputs/studies/flutter_velocity_terms/response_fit.csv
      - outputs/studies/flutter_velocity_terms/reduced_wake_error.csv
      - outputs/studies/flutter_velocity_terms/tip_deflections.png
      - outputs/studies/flutter_velocity_terms/lag_damping.png
      - outputs/studies/flutter_velocity_terms/eigenvalues_vs_pitch.png
      - outputs/studies/flutter_velocity_terms/root_locus.png
      - outputs/studies/flutter_velocity_terms/mode_composition.png
      - outputs/studies/flutter_velocity_terms/time_response.png
      - outputs/studies/flutter_velocity_terms/flutter_boundary.png
      - outputs/studies/flutter_velocity_terms/report.md
      - outputs/studies/flutter_velocity_terms/report.stamp.json
      - outputs/studies/flutter_velocity_terms/manifest.json:
          cache: false
    metrics:
      - outputs/studies/flutter_velocity_terms/metrics.json:
          cache: false
  time_response:
    cmd: python -m pipeline +study=time_response
    deps:
      - rotorcore
      - pipeline
      - conf/config.yaml
      - conf/rotor
      - conf/aero
      - conf/wake
      - conf/structure
      - conf/mrom
      - conf/hover
      - conf/solver
      - conf/sweep
      - conf/cluster
      - conf/study/time_response.yaml
    params:
      - conf/study/time_response.yaml:
          - study_name
          - rotor
          - sweep
    outs:
      - outputs/studies/time_response/equilibrium.csv
      - outputs/studies/time_response/eigenvalues.csv
      - outputs/studies/time_response/flutter_boundary.csv
      - outputs/studies/time_response/time_response.csv
      - outputs/studies/time_response/cpu_time.csv
      - outputs/studies/time_response/response_fit.csv
      - outputs/studies/time_response/reduced_wake_error.csv
      - outputs/studies/time_response/tip_deflections.png
      - outputs/studies/time_response/lag_damping.png
      - outputs/studies/time_response/eigenvalues_vs_pitch.png
      - outputs/studies/time_response/root_locus.png
      - outputs/studies/time_response/mode_composition.png
      - outputs/studies/time_response/time_response.png
      - outputs/studies/time_response/flutter_boundary.png
      - outputs/studies/time_response/report.md
      - outputs/studies/time_response/report.stamp.json
      - outputs/studies/time_response/manifest.json:
          cache: false
    metrics:
      - outputs/studies/time_response/metrics.json:
          cache: false
  cpu_time:
    cmd: python -m pipeline +study=cpu_time
    deps:
      - rotorcore
      - pipeline
      - conf/config.yaml
      - conf/rotor
      - conf/aero
      - conf/wake
      - conf/structure
      - conf/mrom
      - conf/hover
      - conf/solver
      - conf/sweep
      - conf/cluster
      - conf/study/cpu_time.yaml
    params:
      - conf/study/cpu_time.yaml:
          - study_name
          - rotor
          - sweep
    outs:
      - outputs/studies/cpu_time/equilibrium.csv
      - outputs/studies/cpu_time/eigenvalues.csv
      - outputs/studies/cpu_time/flutter_boundary.csv
      - outputs/studies/cpu_time/time_response.csv
      - outputs/studies/cpu_time/cpu_time.csv
      - outputs/studies/cpu_time/response_fit.csv
      - outputs/studies/cpu_time/reduced_wake_error.csv
      - outputs/studies/cpu_time/tip_deflections.png
      - outputs/studies/cpu_time/lag_damping.png
      - outputs/studies/cpu_time/eigenvalues_vs_pitch.png
      - outputs/studies/cpu_time/root_locus.png
      - outputs/studies/cpu_time/mode_composition.png
      - outputs/studies/cpu_time/time_response.png
      - outputs/studies/cpu_time/flutter_boundary.png
      - outputs/studies/cpu_time/report.md
      - outputs/studies/cpu_time/report.stamp.json
      - outputs/studies/cpu_time/manifest.json:
          cache: false
    metrics:
      - outputs/studies/cpu_time/metrics.json:
          cache: false
  mrom_convergence:
    cmd: python -m pipeline +study=mrom_convergence
    deps:
      - rotorcore
      - pipeline
      - conf/config.yaml
      - conf/rotor
      - conf/aero
      - conf/wake
      - conf/structure
      - conf/mrom
      - conf/hover
      - conf/solver
      - conf/sweep
      - conf/cluster
      - conf/study/mrom_convergence.yaml
    params:
      - conf/study/mrom_convergence.yaml:
          - study_name
          - parts
          - mrom_convergence
          - sweep
    outs:
      - outputs/studies/mrom_convergence/equilibrium.csv
      - outputs/studies/mrom_convergence/eigenvalues.csv
      - outputs/studies/mrom_convergence/flutter_boundary.csv
      - outputs/studies/mrom_convergence/time_response.csv
      - outputs/studies/mrom_convergence/cpu_time.csv
      - outputs/studies/mrom_convergence/response_fit.csv
      - outputs/studies/mrom_convergence/reduced_wake_error.csv
      - outputs/studies/mrom_convergence/tip_deflections.png
      - outputs/studies/mrom_convergence/lag_damping.png
      - outputs/studies/mrom_convergence/eigenvalues_vs_pitch.png
      - outputs/studies/mrom_convergence/root_locus.png
      - outputs/studies/mrom_convergence/mode_composition.png
      - outputs/studies/mrom_convergence/time_response.png
      - outputs/studies/mrom_convergence/flutter_boundary.png
      - outputs/studies/mrom_convergence/mrom_error.csv
      - outputs/studies/mrom_convergence/mrom_error.png
      - outputs/studies/mrom_convergence/wake_spectrum.png
      - outputs/studies/mrom_convergence/report.md
      - outputs/studies/mrom_convergence/report.stamp.json
      - outputs/studies/mrom_convergence/manifest.json:
          cache: false
    metrics:
      - outputs/studies/mrom_convergence/metrics.json:
          cache: false
  sharpe_correlation:
    cmd: python -m pipeline +study=sharpe_correlation
    deps:
      - rotorcore
      - pipeline
      - conf/config.yaml
      - conf/rotor
      - conf/aero
      - conf/wake
      - conf/structure
      - conf/mrom
      - conf/hover
      - conf/solver
      - conf/sweep
      - conf/cluster
      - conf/study/sharpe_correlation.yaml
    params:
      - conf/study/sharpe_correlation.yaml:
          - study_name
          - parts
          - sweep
  paper:
    cmd: python -m pipeline +study=paper
    deps:
      - rotorcore
      - pipeline
      - conf/config.yaml
      - conf/rotor
      - conf/aero
      - conf/wake
      - conf/structure
      - conf/mrom
      - conf/hover
      - conf/solver
      - conf/sweep
      - conf/cluster
      - conf/study/paper.yaml
    params:
      - conf/study/paper.yaml:
          - study_name
          - parts
          - hover
          - sweep
    outs:
      - outputs/studies/paper/equilibrium.csv
      - outputs/studies/paper/eigenvalues.csv
      - outputs/studies/paper/flutter_boundary.csv
      - outputs/studies/paper/time_response.csv
      - outputs/studies/paper/cpu_time.csv
      - outputs/studies/paper/response_fit.csv
      - outputs/studies/paper/reduced_wake_error.csv
      - outputs/studies/paper/attribution.csv
      - outputs/studies/paper/paper_comparison.csv
      - outputs/studies/paper/attribution.png
      - outputs/studies/paper/tip_deflections.png
      - outputs/studies/paper/lag_damping.png
      - outputs/studies/paper/eigenvalues_vs_pitch.png
      - outputs/studies/paper/root_locus.png
      - outputs/studies/paper/mode_composition.png
      - outputs/studies/paper/time_response.png
      - outputs/studies/paper/flutter_boundary.png
      - outputs/studies/paper/pressure.csv
      - outputs/studies/paper/sectional_loads.csv
      - outputs/studies/paper/thrust.csv
      - outputs/studies/paper/wake_geometry.csv
      - outputs/studies/paper/pressure_error.csv
      - outputs/studies/paper/cp_r068_r080.png
      - outputs/studies/paper/cp_stations.png
      - outputs/studies/paper/spanwise_loading.png
      - outputs/studies/paper/thrust_vs_collective.png
      - outputs/studies/paper/wake_geometry.png
      - outputs/studies/paper/report.md
      - outputs/studies/paper/report.stamp.json
      - outputs/studies/paper/manifest.json:
          cache: false
    metrics:
      - outputs/studies/paper/metrics.json:
          cache: false
