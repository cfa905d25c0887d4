"""Audit tests of pipeline.plan: what each stage's key depends on (pipeline/plan.py's module docstring and
docs/ARCHITECTURE.md's stage graph).  A key that leaves out a value its stage reads gives a stale cached result
when that value is edited; these tests edit one config value at a time and compare the plans' keys."""

from __future__ import annotations

import pytest

PANEL = ("+study=smoke", "aero=panel3d", "sweep.methods=[direct,mrom]", "sweep.n_modes=[4]",
         "sweep.pitch_deg=[4,8]", "sweep.response_pitch_deg=[8]", "sweep.flutter_modes=[]")


@pytest.fixture(scope="module")
def plan_keys(tmp_path_factory):
    """plan_keys(*overrides) -> {stage: {labels-tuple: key}} of the plan of the composed config."""
    from pipeline.app import compose_config
    from pipeline.plan import build_plan
    from pipeline.stages import default_registry

    root = tmp_path_factory.mktemp("audit_plan") / "outputs"
    registry = default_registry()

    def _keys(*overrides):
        plan = build_plan(compose_config([f"paths.root={root}", "cluster=sync", *overrides]), registry)
        out: dict[str, dict[tuple, str]] = {}
        for task in plan.tasks.values():
            # (static_correction is a label of the reduced-wake points, and what one test edits)
            label = tuple(sorted((k, str(v)) for k, v in task.labels.items() if k != "static_correction"))
            assert label not in out.setdefault(task.stage, {}), (task.stage, label)
            out[task.stage][label] = task.key
        return out

    return _keys


def _changed(before, after, stage):
    assert before[stage].keys() == after[stage].keys(), stage
    return {label for label in before[stage] if before[stage][label] != after[stage][label]}


def test_equilibrium_keys_follow_the_newton_settings_and_the_structure(plan_keys):
    """equilibrium: the whole rotor, structure, aero model, Newton settings, pitch."""
    base = plan_keys("+study=smoke")
    for override in ("solver.equilibrium_tol=1e-9", "solver.equilibrium_max_iter=7",
                     "solver.continuation_step_deg=1.5", "structure.n_lag=1"):
        edited = plan_keys("+study=smoke", override)
        assert _changed(base, edited, "equilibrium") == set(base["equilibrium"]), override


def test_reduced_eigen_keys_follow_the_static_correction_and_nothing_upstream_moves(plan_keys):
    """eigen / response: method, n_modes, static correction (+ linearize, mrom keys)."""
    base = plan_keys(*PANEL, "mrom.static_correction=true")
    edited = plan_keys(*PANEL, "mrom.static_correction=false")
    for stage in ("geometry", "influence", "mrom", "equilibrium", "linearize"):
        assert not _changed(base, edited, stage), stage
    for stage in ("eigen", "response"):
        changed = _changed(base, edited, stage)
        reduced = {label for label in base[stage] if ("method", "mrom") in label}
        assert reduced and changed == reduced, stage      # the direct wake has no static correction


def test_response_keys_follow_the_response_length_and_perturbation(plan_keys):
    base = plan_keys("+study=smoke")
    for override in ("solver.response_revolutions=7", "solver.response_perturbation=0.05"):
        edited = plan_keys("+study=smoke", override)
        assert _changed(base, edited, "response") == set(base["response"]), override
        for stage in ("equilibrium", "linearize", "eigen", "flutter"):
            assert not _changed(base, edited, stage), (override, stage)


def test_strip_flutter_search_is_redone_only_when_the_pitch_range_changes(plan_keys):
    """flutter (strip): pitch bracket [min, max] of sweep.pitch_deg; an inner pitch keeps the search."""
    base = plan_keys("+study=smoke", "sweep.pitch_deg=[0,4,8]")
    inner = plan_keys("+study=smoke", "sweep.pitch_deg=[0,2,4,8]")
    wider = plan_keys("+study=smoke", "sweep.pitch_deg=[0,4,8,10]")
    assert base["flutter"] and not _changed(base, inner, "flutter")
    assert _changed(base, wider, "flutter") == set(base["flutter"])
    scan = plan_keys("+study=smoke", "sweep.pitch_deg=[0,4,8]", "solver.flutter_n_scan=9")
    assert _changed(base, scan, "flutter") == set(base["flutter"])


def test_hover_keys_follow_the_tip_mach_number_and_the_stations_not_the_geometry(plan_keys):
    """hover: tip Mach number and pressure stations (+ geometry key of the hover rotor)."""
    base = plan_keys("+study=caradonna_tung")
    for override in ("hover.tip_mach=0.6", "hover.stations=[0.5,0.8]"):
        edited = plan_keys("+study=caradonna_tung", override)
        assert base["hover"] and _changed(base, edited, "hover") == set(base["hover"]), override
        assert not _changed(base, edited, "geometry"), override


def test_every_key_changes_with_the_code_fingerprint(plan_keys, monkeypatch):
    """The key includes the fingerprint of the code that computes the stage: edited physics, new keys."""
    import pipeline.plan as plan_mod

    base = plan_keys("+study=smoke")
    real = plan_mod.code_fingerprint
    monkeypatch.setattr(plan_mod, "code_fingerprint", lambda modules: real(modules)[::-1])
    edited = plan_keys("+study=smoke")
    for stage in base:
        assert _changed(base, edited, stage) == set(base[stage]), stage


def test_strip_tasks_carry_the_strip_fingerprint(tmp_path):
    """The 2-D strip tasks of the stages that serve both models carry the narrower fingerprint of
    ``code_modules_by_model['strip2d']`` (so that editing the panel code leaves 2-D results cached)."""
    from pipeline.app import compose_config
    from pipeline.fingerprint import code_fingerprint
    from pipeline.plan import build_plan
    from pipeline.stages import default_registry

    registry = default_registry()
    plan = build_plan(compose_config([f"paths.root={tmp_path}", "cluster=sync", "+study=smoke"]), registry)
    checked = 0
    for stage in ("equilibrium", "linearize", "eigen", "response", "flutter"):
        modules = getattr(registry[stage], "code_modules_by_model", {}).get("strip2d")
        if modules is None:
            continue
        strip = code_fingerprint(modules)
        assert strip != code_fingerprint(registry[stage].code_modules), stage
        assert {t.code for t in plan.by_stage(stage)} == {strip}, stage
        checked += 1
    assert checked >= 3


def test_no_flutter_search_over_a_single_pitch(plan_keys):
    """A sweep of one pitch has no bracket: the plan holds no flutter task (a search on [8, 8] would have
    nothing to bracket); two pitches get one."""
    assert not plan_keys("+study=smoke", "sweep.pitch_deg=[8]").get("flutter")
    assert plan_keys("+study=smoke", "sweep.pitch_deg=[4,8]").get("flutter")
