"""Code fingerprints: editing the physics a stage uses changes its key; unrelated modules do not."""

import sys

import pytest

from pipeline.fingerprint import code_fingerprint, module_closure


@pytest.fixture
def demo_package(tmp_path, monkeypatch):
    pkg = tmp_path / "fpdemo"
    pkg.mkdir()
    (pkg / "__init__.py").write_text('"""demo"""\n')
    (pkg / "solver.py").write_text("from .kernels import kernel\n\ndef solve():\n    return kernel()\n")
    (pkg / "kernels.py").write_text("def kernel():\n    from fpdemo import constants\n    return constants.C\n")
    (pkg / "constants.py").write_text("C = 1.0\n")
    (pkg / "unrelated.py").write_text("X = 2\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    yield pkg
    for name in [m for m in sys.modules if m.startswith("fpdemo")]:
        del sys.modules[name]


def test_closure_follows_relative_absolute_and_function_level_imports(demo_package):
    closure = module_closure(["fpdemo.solver"], followed=("fpdemo",))
    assert set(closure) == {"fpdemo", "fpdemo.solver", "fpdemo.kernels", "fpdemo.constants"}


def test_fingerprint_changes_with_a_dependency_only(demo_package):
    before = code_fingerprint(["fpdemo.solver"], followed=("fpdemo",))
    (demo_package / "unrelated.py").write_text("X = 3\n")
    assert code_fingerprint(["fpdemo.solver"], followed=("fpdemo",)) == before
    (demo_package / "constants.py").write_text("C = 1.5\n")
    assert code_fingerprint(["fpdemo.solver"], followed=("fpdemo",)) != before


def test_comments_and_docstrings_do_not_change_the_fingerprint(demo_package):
    before = code_fingerprint(["fpdemo.solver"], followed=("fpdemo",))
    (demo_package / "kernels.py").write_text('"""Kernels."""\n# a comment\n\ndef kernel():\n    """The kernel."""\n'
                                             '    from fpdemo import constants  # why\n\n    return constants.C\n')
    assert code_fingerprint(["fpdemo.solver"], followed=("fpdemo",)) == before
    (demo_package / "kernels.py").write_text("def kernel():\n    from fpdemo import constants\n"
                                             "    return 2 * constants.C\n")
    assert code_fingerprint(["fpdemo.solver"], followed=("fpdemo",)) != before


def test_physics_stage_fingerprint_covers_the_modules_it_calls():
    from pipeline.stages import default_registry

    registry = default_registry()
    closure = module_closure(registry["eigen"].code_modules)
    assert {"rotorcore.stability", "rotorcore.aero.strip", "rotorcore.structure.beam",
            "pipeline.stages.eigen"} <= set(closure)


def test_chain_and_wake_helpers_stay_out_of_the_geometry_fingerprint():
    """Editing the aeroelastic chain's helpers (``_chain``) or the reduced wakes (``_wakes``, the basis
    modules) must not recompute the free-wake geometry, influence or hover stages; the stages that run them
    must see the edit."""
    from pipeline.stages import default_registry

    registry = default_registry()
    helpers = {"pipeline.stages._chain", "pipeline.stages._wakes", "rotorcore.mrom_balanced",
               "rotorcore.aeroelastic3d"}
    for name in ("geometry", "influence", "hover"):
        assert not helpers & set(module_closure(registry[name].code_modules)), name
    for name in ("eigen", "response", "flutter", "mrom_error"):
        assert helpers <= set(module_closure(registry[name].code_modules)), name
    chain = set(module_closure(registry["linearize"].code_modules))
    assert "pipeline.stages._chain" in chain and "pipeline.stages._wakes" not in chain


def test_report_key_covers_the_rotorcore_code_the_report_computes_with():
    """The report fits the time histories (rotorcore.modal_fit) and the 2-D Cp floor (section2d) itself: an
    edit there must refresh the report of a study whose stage results are all cached."""
    from pipeline.report import REPORT_MODULES

    assert {"rotorcore.modal_fit", "rotorcore.aero.section2d"} <= set(module_closure(REPORT_MODULES))


def test_strip_tasks_are_fingerprinted_on_every_module_they_run(compose):
    """The 2-D strip tasks of the stages that serve both models carry a narrower fingerprint
    (``code_modules_by_model``): run the smoke study (2-D, every stage kind) with each stage's compute traced,
    and check that every rotorcore module and pipeline stage helper whose code ran is in that closure, and that
    the panel code is not (editing it must leave 2-D results cached)."""
    from pathlib import Path

    import pipeline
    import rotorcore
    from pipeline.run import run_study
    from pipeline.stages import default_registry

    roots = {"rotorcore": Path(rotorcore.__file__).parent, "pipeline": Path(pipeline.__file__).parent}
    ran: dict[str, set[str]] = {}

    def module_of(filename: str) -> str | None:
        path = Path(filename)
        for package, root in roots.items():
            if path.is_relative_to(root) and path.suffix == ".py":
                parts = [package, *path.relative_to(root).with_suffix("").parts]
                return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        return None

    class Traced:
        def __init__(self, stage):
            self._stage = stage

        def __getattr__(self, name):
            return getattr(self._stage, name)

        def compute(self, config, upstream):
            seen = ran.setdefault(self._stage.name, set())

            def profile(frame, event, arg):
                if event == "call":
                    name = module_of(frame.f_code.co_filename)
                    if name:
                        seen.add(name)

            sys.setprofile(profile)
            try:
                return self._stage.compute(config, upstream)
            finally:
                sys.setprofile(None)

    registry = {name: Traced(stage) for name, stage in default_registry().items()}
    run_study(compose("+study=smoke"), registry=registry)
    assert {"equilibrium", "linearize", "eigen", "response", "flutter"} <= set(ran)
    # StageOutput, Artifact, canonical JSON (a memo key): plumbing in no stage's list, 2-D or 3-D
    infrastructure = {"pipeline.stages", "pipeline.store", "pipeline.cache"}
    for name in ("equilibrium", "linearize", "eigen", "response", "flutter"):
        modules = default_registry()[name].code_modules_by_model["strip2d"]
        closure = set(module_closure(modules))
        missing = {m for m in ran[name] if m not in closure and m not in infrastructure}
        assert not missing, f"{name}: the 2-D task ran {sorted(missing)}, which its fingerprint leaves out"
        assert {"rotorcore.coupled", "rotorcore.aeroelastic3d", "rotorcore.aero.kernels"}.isdisjoint(closure)
