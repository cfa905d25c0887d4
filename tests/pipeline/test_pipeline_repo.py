"""The repository's entry points agree with each other: README commands, .ci/run, dvc.yaml, studies."""

from pathlib import Path

import yaml

from pipeline.figures import FIGURES
from pipeline.hover_report import HOVER_FIGURES, HOVER_TABLES
from pipeline.mrom_report import MROM_FIGURES, MROM_TABLES
from pipeline.report import TABLES

REPO = Path(__file__).resolve().parents[2]


def _readme_commands():
    lines = (REPO / "README.md").read_text().splitlines()
    start = lines.index("```bash")
    return lines[start + 1], lines[start + 2]


def test_readme_opens_with_the_install_and_run_and_the_test_commands():
    lines = (REPO / "README.md").read_text().splitlines()
    assert lines.index("```bash") <= 3  # at the very top
    run, test = _readme_commands()
    assert run.startswith("pip install") and "python -m pipeline +study=" in run
    assert test.startswith("pip install") and "pytest" in test
    study = run.split("+study=")[1].split()[0]
    assert (REPO / "conf" / "study" / f"{study}.yaml").is_file()
    assert "## Python API" in lines


def test_ci_runs_exactly_the_readme_test_command_then_dvc_repro():
    script = (REPO / ".ci" / "run").read_text().splitlines()
    _, test = _readme_commands()
    assert script[0] == "#!/usr/bin/env bash" and "set -euo pipefail" in script
    assert test in script
    assert script.index(test) < script.index("dvc repro smoke")
    assert (REPO / ".ci" / "run").stat().st_mode & 0o111


def test_dvc_has_one_stage_per_study_with_the_report_files_as_outs():
    dvc = yaml.safe_load((REPO / "dvc.yaml").read_text())
    studies = {p.stem for p in (REPO / "conf" / "study").glob("*.yaml")}
    assert set(dvc["stages"]) == studies
    expected = {f"{t}.csv" for t in TABLES} | {f"{f}.png" for f in FIGURES} | {"report.md",
                                                                                  "report.stamp.json",
                                                                                  "manifest.json"}
    hover = {f"{t}.csv" for t in HOVER_TABLES} | {f"{f}.png" for f in HOVER_FIGURES}
    for name, stage in dvc["stages"].items():
        assert stage["cmd"] == f"python -m pipeline +study={name}"
        study = yaml.safe_load((REPO / "conf" / "study" / f"{name}.yaml").read_text())
        if "hover" in study.get("parts", []):  # the hover part writes its own tables and figures too
            expected_here = expected | hover
        elif "mrom_convergence" in study.get("parts", []):
            expected_here = expected | {f"{t}.csv" for t in MROM_TABLES} | {f"{f}.png" for f in MROM_FIGURES}
        elif "sharpe" in study.get("parts", []):  # stops before writing anything (no measured data here)
            assert "outs" not in stage
            continue
        else:
            expected_here = expected
        if (study.get("sweep") or {}).get("attribution_modes"):   # the attribution stage's table and figure
            expected_here = expected_here | {"attribution.csv", "attribution.png"}
        if name == "paper":      # every statement of the paper answered (other studies: some, or none)
            expected_here = expected_here | {"paper_comparison.csv"}
        assert {"rotorcore", "pipeline", f"conf/study/{name}.yaml"} <= set(stage["deps"])
        outs = {(o if isinstance(o, str) else next(iter(o))) for o in stage["outs"]}
        assert {Path(o).name for o in outs} == expected_here
        assert all(o.startswith(f"outputs/studies/{name}/") for o in outs)
        assert not any(str(d).startswith("outputs/cache") for d in stage["deps"] + list(outs))
    assert (REPO / ".dvc" / "config").is_file()
