"""Partial re-runs: what a config change recomputes, with the stand-in stages (no physics).

The stand-in registry includes the panel-model stages, so the tests also prove that changing omega_v
reuses geometry/influence/mrom and that changing n_modes reuses everything up to linearize.
"""

import json

import pandas as pd
import pytest
from manifest_helpers import statuses
from pipeline_standin import REGISTRY

from pipeline.report import TABLES
from pipeline.run import run_study
from pipeline.store import ArtifactStore

SMALL = ("+study=smoke", "sweep.pitch_deg=[0,4,8,12]", "sweep.response_pitch_deg=[8]",
         "sweep.flutter_modes=[lag,flap]")
PANEL = ("aero=panel3d", "sweep.methods=[direct,mrom]", "sweep.n_modes=[4,20]")


def _csv_bytes(outputs, study="smoke"):
    folder = outputs / "studies" / study
    return {name: (folder / f"{name}.csv").read_bytes() for name in TABLES}


def _computed(manifest):
    return {stage: s.count("computed") for stage, s in statuses(manifest).items()}


def test_second_run_computes_nothing_and_csvs_are_byte_identical(compose, outputs):
    cfg = compose(*SMALL)
    first = run_study(cfg, registry=REGISTRY)
    assert first["n_cached"] == 0
    assert _computed(first) == {"equilibrium": 4, "linearize": 4, "eigen": 4, "response": 1, "flutter": 2,
                                "report": 1}
    before = _csv_bytes(outputs)
    second = run_study(cfg, registry=REGISTRY)
    assert second["n_computed"] == 0
    assert {e["status"] for e in second["stages"]} == {"cached"}
    # nothing spent this time; the CPU time of each stored result is still reported
    assert all(e["cpu_s"] == 0 for e in second["stages"])
    first_cpu = {e["key"]: e["cpu_s"] for e in first["stages"]}
    assert all(e["artifact_cpu_s"] == first_cpu[e["key"]] for e in second["stages"] if e["stage"] != "report")
    assert _csv_bytes(outputs) == before
    # regenerating the report from the cache alone (e.g. after DVC removed the outs) gives the same bytes
    for path in (outputs / "studies" / "smoke").iterdir():
        path.unlink()
    third = run_study(cfg, registry=REGISTRY)
    assert statuses(third)["report"] == ["computed"] and third["n_computed"] == 1
    assert _csv_bytes(outputs) == before


def test_tables_have_the_issue_columns_and_stand_in_values(compose, outputs):
    run_study(compose(*SMALL), registry=REGISTRY)
    from pipeline.analysis import load_results

    tables = load_results("smoke", root=outputs)
    for name, columns in TABLES.items():
        assert list(tables[name].columns[: len(columns)]) == columns, name
    eq = tables["equilibrium"]
    assert list(eq["pitch_deg"]) == [0, 4, 8, 12] and eq["converged"].all()
    # Equilibrium stand-in: tip_flap = 0.3 theta[rad], tip_torsion = -0.05 theta[rad] -> degrees in the table
    assert eq["tip_flap"].iloc[2] == pytest.approx(0.3 * 8 * 3.141592653589793 / 180, rel=1e-12)
    assert eq["tip_torsion_deg"].iloc[3] == pytest.approx(-0.05 * 12, rel=1e-9)
    flutter = tables["flutter_boundary"]
    assert flutter.set_index("mode")["critical_pitch_deg"]["lag"] == pytest.approx(0.2 * 180 / 3.141592653589793)
    assert flutter.set_index("mode")["critical_pitch_deg"].isna()["flap"]  # empty: no crossing
    response = tables["time_response"]
    assert set(response["pitch_deg"]) == {8} and response["psi_deg"].iloc[-1] == pytest.approx(3600.0)
    cpu = tables["cpu_time"]
    assert set(cpu["stage"]) == {"equilibrium", "linearize", "eigen", "response", "flutter"}
    assert load_results("smoke", "equilibrium", root=outputs).equals(eq)
    with pytest.raises(FileNotFoundError, match="no_such_study"):
        load_results("no_such_study", root=outputs)
    # the optional tables: only those the study wrote are loaded; asking for a missing one names the file
    assert set(tables) == set(TABLES)
    with pytest.raises(FileNotFoundError, match="attribution.csv"):
        load_results("smoke", "attribution", root=outputs)
    with pytest.raises(KeyError, match="no_such_table"):
        load_results("smoke", "no_such_table", root=outputs)


def test_every_optional_table_a_study_can_write_is_loadable_by_name():
    import sys

    from pipeline.analysis import OPTIONAL_TABLES
    from pipeline.hover_report import HOVER_TABLES

    assert set(HOVER_TABLES) <= set(OPTIONAL_TABLES)
    assert {"mrom_error", "attribution", "paper_comparison", "sharpe_correlation"} <= set(OPTIONAL_TABLES)
    # loading results in a notebook must not import the figure code (it selects matplotlib's Agg backend)
    import subprocess

    code = "import sys, pipeline.analysis; print('pipeline.hover_report' in sys.modules, 'matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["False", "False"]


def test_cpu_ratio_sets_each_method_against_the_direct_wake_at_its_own_points(compose, outputs):
    """A wake model run only at the response pitch (sweep.response_methods) is compared with the direct wake
    at that pitch, not with the whole sweep's direct time (which made root-matched look 9 x cheaper than
    it is per point in the paper study); a method run at every pitch with the whole sweep's."""
    from pipeline.plan import build_plan
    from pipeline.run import cache_dir

    cfg = compose(*SMALL, *PANEL, "sweep.response_methods=[root_matched]", "mrom.root_matched_basis=balanced")
    run_study(cfg, registry=REGISTRY)
    store, plan = ArtifactStore(cache_dir(cfg)), build_plan(cfg, REGISTRY)
    direct = {t.labels["pitch_deg"]: store.timing("eigen", t.key)["cpu_s"]
              for t in plan.by_stage("eigen") if t.labels["method"] == "direct"}
    assert sorted(direct) == [0, 4, 8, 12] and all(v > 0 for v in direct.values())
    cpu = pd.read_csv(outputs / "studies" / "smoke" / "cpu_time.csv")
    eigen = cpu[cpu["stage"] == "eigen"].set_index(["method", "n_modes"])
    for n_modes in (4, 20):
        row = eigen.loc[("root_matched", n_modes)]
        assert row["n_tasks"] == 1
        assert row["direct_cpu_s"] == pytest.approx(direct[8], rel=1e-12)         # the response pitch only
        assert row["ratio_to_direct"] == pytest.approx(row["cpu_s"] / direct[8], rel=1e-12)
        row = eigen.loc[("mrom", n_modes)]
        assert row["n_tasks"] == 4 and row["direct_cpu_s"] == pytest.approx(sum(direct.values()), rel=1e-12)
        assert row["ratio_to_direct"] == pytest.approx(row["cpu_s"] / sum(direct.values()), rel=1e-12)
    assert eigen.loc[("direct", 0), "ratio_to_direct"] == 1.0


def test_changing_omega_v_recomputes_equilibrium_and_later_only(compose):
    run_study(compose(*SMALL, *PANEL), registry=REGISTRY)
    manifest = run_study(compose(*SMALL, *PANEL, "rotor.omega_v=0.8"), registry=REGISTRY)
    st = statuses(manifest)
    for stage in ("geometry", "influence", "mrom"):
        assert set(st[stage]) == {"cached"}, stage
    for stage in ("equilibrium", "linearize", "eigen", "response", "flutter", "report"):
        assert set(st[stage]) == {"computed"}, stage


def test_changing_n_modes_reuses_everything_up_to_linearize(compose):
    run_study(compose(*SMALL, *PANEL), registry=REGISTRY)
    # a mode count inside the computed basis (the basis holds the largest n_modes of the sweep, 20)
    manifest = run_study(compose(*SMALL, "aero=panel3d", "sweep.methods=[direct,mrom]", "sweep.n_modes=[4,8,20]"),
                         registry=REGISTRY)
    st = statuses(manifest)
    for stage in ("geometry", "influence", "mrom", "equilibrium", "linearize"):
        assert set(st[stage]) == {"cached"}, stage
    # direct (n_modes 0), mrom-4 and mrom-20 are reused; only the mrom-8 eigen, response and flutter are new
    assert st["eigen"].count("computed") == 4 and st["eigen"].count("cached") == 12
    assert st["response"].count("computed") == 1 and st["response"].count("cached") == 3
    # 3-D flutter: one search per method, n_modes and mode family (lag, flap)
    assert st["flutter"].count("computed") == 2 and st["flutter"].count("cached") == 6
    # a larger mode count needs a larger basis: only the basis and the MROM results after it are recomputed
    manifest = run_study(compose(*SMALL, "aero=panel3d", "sweep.methods=[direct,mrom]", "sweep.n_modes=[4,30]"),
                         registry=REGISTRY)
    st = statuses(manifest)
    for stage in ("geometry", "influence", "equilibrium", "linearize"):
        assert set(st[stage]) == {"cached"}, stage
    assert set(st["mrom"]) == {"computed"}


def test_adding_one_pitch_computes_only_the_new_point(compose):
    run_study(compose(*SMALL), registry=REGISTRY)
    manifest = run_study(compose("+study=smoke", "sweep.pitch_deg=[0,4,6,8,12]", "sweep.response_pitch_deg=[8]",
                                 "sweep.flutter_modes=[lag,flap]"), registry=REGISTRY)
    computed = [(e["stage"]) for e in manifest["stages"] if e["status"] == "computed"]
    assert computed == ["equilibrium", "linearize", "eigen", "report"]


def test_omega_v_axis_multiplies_the_points(compose, outputs):
    run_study(compose(*SMALL, "sweep.omega_v=[0.7,1.5]"), registry=REGISTRY)
    eq = pd.read_csv(outputs / "studies" / "smoke" / "equilibrium.csv")
    assert list(zip(eq["omega_v"], eq["pitch_deg"])) == [(w, p) for w in (0.7, 1.5) for p in (0, 4, 8, 12)]
    # stand-in equilibrium: tip_lag = -0.01 theta / omega_v
    assert eq["tip_lag"].iloc[7] == pytest.approx(-0.01 * 12 * 3.141592653589793 / 180 / 1.5)


def test_duplicate_sweep_points_are_computed_once(compose):
    # the strip model ignores n_modes: three n_modes values give one eigen task per pitch
    manifest = run_study(compose(*SMALL, "sweep.n_modes=[0,4,20]", "sweep.pitch_deg=[4,4,8]"),
                         registry=REGISTRY)
    assert statuses(manifest)["eigen"] == ["computed", "computed"]


def test_corrupt_artifact_is_reported_and_recomputed(compose, outputs, caplog):
    cfg = compose(*SMALL)
    first = run_study(cfg, registry=REGISTRY)
    victim = next(e for e in first["stages"] if e["stage"] == "linearize")
    store = ArtifactStore(outputs / "cache")
    path = store.path("linearize", victim["key"])
    path.write_bytes(path.read_bytes()[:100])
    with caplog.at_level("WARNING"):
        second = run_study(cfg, registry=REGISTRY)
    entry = next(e for e in second["stages"] if e["key"] == victim["key"])
    assert entry["status"] == "computed" and "corrupt" in entry["note"]
    assert any("corrupt artifact" in r.message for r in caplog.records)
    assert [e["stage"] for e in second["stages"] if e["status"] == "computed"] == ["linearize"]
    assert store.probe("linearize", victim["key"]) == ("ok", "")


def test_unconverged_point_is_cached_and_reported(compose, outputs):
    cfg = compose("+study=smoke", "sweep.pitch_deg=[4,42]", "sweep.response_pitch_deg=[]")  # the stand-in fails above 40 deg
    run_study(cfg, registry=REGISTRY)
    eq = pd.read_csv(outputs / "studies" / "smoke" / "equilibrium.csv")
    assert list(eq["converged"]) == [True, False] and eq["tip_flap"].isna().tolist() == [False, True]
    eig = pd.read_csv(outputs / "studies" / "smoke" / "eigenvalues.csv")
    assert set(eig["pitch_deg"]) == {4}
    assert run_study(cfg, registry=REGISTRY)["n_computed"] == 0


def test_manifest_lists_every_key_with_status_and_cpu(compose, outputs):
    run_study(compose(*SMALL), registry=REGISTRY)
    manifest = json.loads((outputs / "studies" / "smoke" / "manifest.json").read_text())
    assert manifest["study"] == "smoke"
    for entry in manifest["stages"]:
        assert entry["status"] in ("computed", "cached") and len(entry["key"]) == 64
        assert entry["cpu_s"] >= 0
    assert len({e["key"] for e in manifest["stages"]}) == len(manifest["stages"])
    # the strip model skips the panel stages, and says so
    assert set(manifest["skipped_stages"]) == {"geometry", "influence", "mrom", "band_basis", "hover",
                                                  "mrom_error", "attribution"}
    assert not {"geometry", "influence", "mrom"} & {e["stage"] for e in manifest["stages"]}


def test_studies_share_the_cache(compose, outputs):
    run_study(compose(*SMALL), registry=REGISTRY)
    other = run_study(compose(*SMALL, "study_name=smoke_copy"), registry=REGISTRY)
    assert [e["stage"] for e in other["stages"] if e["status"] == "computed"] == ["report"]
    assert _csv_bytes(outputs, "smoke_copy")["equilibrium"] == _csv_bytes(outputs)["equilibrium"]


def test_a_failing_task_keeps_every_other_result_and_the_rerun_resumes(compose, outputs):
    from pipeline_standin import FAILING_REGISTRY

    cfg = compose("+study=smoke", "sweep.pitch_deg=[0,4,8]", "sweep.response_pitch_deg=[]",
                  "sweep.flutter_modes=[]")
    with pytest.raises(RuntimeError, match="stand-in linearize failure") as failure:
        run_study(cfg, registry=FAILING_REGISTRY)
    assert "linearize at" in str(failure.value) and "pitch_deg=4" in str(failure.value)   # names the case
    assert not (outputs / "studies" / "smoke" / "manifest.json").exists()
    done = {stage.name: len(list(stage.glob("*.h5"))) for stage in (outputs / "cache").iterdir()}
    assert done == {"equilibrium": 3, "linearize": 2, "eigen": 2}  # only the 4-deg chain is missing
    manifest = run_study(cfg, registry=REGISTRY)
    assert [e["stage"] for e in manifest["stages"] if e["status"] == "computed"] == ["linearize", "eigen",
                                                                                     "report"]


def test_sync_executor_holds_the_blas_pool_at_blas_threads_while_tasks_run_and_restores_it(compose):
    """cluster=sync runs the tasks in this process with its BLAS pool at cluster.blas_threads (default 1, as in
    the dask workers), whatever the environment gave it, and gives the pool back on close."""
    from threadpoolctl import threadpool_info, threadpool_limits

    from pipeline.cluster import make_executor

    def blas_threads():
        return {pool["num_threads"] for pool in threadpool_info() if pool["user_api"] == "blas"}

    # composed first: validation loads scipy's BLAS too, and a library loaded later is outside the limits below
    configs = {expected: compose("+study=smoke", "cluster=sync", *([setting] if setting else []))
               for setting, expected in ((None, 1), ("cluster.blas_threads=2", 2))}
    with threadpool_limits(limits=3, user_api="blas"):          # as an uncapped environment would be
        before = blas_threads()
        assert before == {3}
        for expected, cfg in configs.items():
            assert cfg.cluster.blas_threads == expected
            executor = make_executor(cfg.cluster)
            try:
                seen = executor.submit(blas_threads).result()
            finally:
                executor.close()
            assert seen == {expected}
            assert blas_threads() == before
