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
