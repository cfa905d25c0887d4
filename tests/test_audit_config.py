"""Audit tests of pipeline.config.validate: impossible values stop the run with a ConfigError whose message
starts with the offending key (pipeline/config.py, ``validate``; docs/ARCHITECTURE.md's Config section), and
values on the documented boundary are accepted."""

from __future__ import annotations

import pytest

from pipeline.config import ConfigError


@pytest.fixture
def compose(tmp_path):
    from pipeline.app import compose_config

    def _compose(*overrides):
        return compose_config([f"paths.root={tmp_path / 'outputs'}", "cluster=sync", *overrides])

    return _compose


@pytest.mark.parametrize("overrides, key", [
    (("+study=smoke", "solver.flutter_n_scan=1"), "solver.flutter_n_scan"),        # must be >= 2
    (("+study=smoke", "study_name=a/b"), "study_name"),                             # a plain folder name
    (("+study=smoke", "study_name=.hidden"), "study_name"),
    (("+study=smoke", "sweep.n_modes=[0,-4]"), "sweep.n_modes"),                    # mode counts >= 0
    (("+study=smoke", "sweep.methods=[]"), "sweep.methods"),                        # not empty
    (("+study=smoke", "sweep.omega_v=[0.7]", "sweep.configurations=[{label:a,omega_v:0.8}]"),
     "sweep.configurations[0].omega_v"),                                            # not both
    (("+study=caradonna_tung", "hover.tip_mach=1.2"), "hover.tip_mach"),           # [0, 1)
    (("+study=caradonna_tung", "hover.stations=[0.5,1.2]"), "hover.stations"),     # r/R in (0, 1)
    (("+study=smoke", "cluster.n_workers=0"), "cluster.n_workers"),                # >= 1
    (("+study=smoke", "cluster.blas_threads=0"), "cluster.blas_threads"),
    (("+study=mrom_convergence", "mrom_convergence.frequencies_per_rev=[1.0,-0.5]"),
     "mrom_convergence.frequencies_per_rev"),                                      # non-negative
    (("+study=smoke", "solver.continuation_step_deg=0"), "solver.continuation_step_deg"),   # > 0
    (("+study=smoke", "solver.response_perturbation=0"), "solver.response_perturbation"),
    (("+study=smoke", "solver.response_revolutions=-1"), "solver.response_revolutions"),
    (("+study=smoke", "solver.equilibrium_tol=0"), "solver.equilibrium_tol"),
    (("+study=smoke", "sweep.response_pitch_deg=[50]"), "sweep.response_pitch_deg"),   # |pitch| <= 45, its own key
])
def test_impossible_value_stops_with_its_key(compose, overrides, key):
    with pytest.raises(ConfigError) as info:
        compose(*overrides)
    assert str(info.value).startswith(key + ":"), str(info.value)


def test_pitch_on_the_documented_limit_is_accepted(compose):
    """|pitch| <= PITCH_LIMIT_DEG (45 deg) is allowed, for the strip model either sign."""
    from pipeline.config import PITCH_LIMIT_DEG

    cfg = compose("+study=smoke", f"sweep.pitch_deg=[-{PITCH_LIMIT_DEG},0,{PITCH_LIMIT_DEG}]",
                  f"sweep.response_pitch_deg=[{PITCH_LIMIT_DEG}]")
    assert cfg.sweep.pitch_deg == [-PITCH_LIMIT_DEG, 0.0, PITCH_LIMIT_DEG]
