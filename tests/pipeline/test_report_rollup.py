"""report.md names the collectives between which the whole-line Betz roll-up station changes."""

from dataclasses import dataclass, field

from pipeline import report


@dataclass
class FakeTask:
    pitch: float
    station: object
    mode: str = "integer"
    wake_model: str = "prescribed"
    stage: str = "geometry"
    labels: dict = field(default_factory=dict)
    config: dict = field(default_factory=dict)

    def __post_init__(self):
        self.key = f"{self.pitch}-{self.mode}"
        self.labels = {"pitch_deg": self.pitch, "configuration": "rotor"}
        self.config = {"wake": {"kind": self.wake_model, "rollup_station": self.mode}}


class FakePlan:
    def __init__(self, tasks):
        self.tasks = tasks

    def by_stage(self, stage):
        return [t for t in self.tasks if t.stage == stage]


class FakeStore:
    def __init__(self, tasks):
        self.meta = {t.key: {"rollup_station": t.station, "wake_model": t.wake_model} for t in tasks}

    def read(self, stage, key):
        return type("Artifact", (), {"meta": self.meta[key]})()


def lines(tasks):
    return report._rollup_station_steps(FakePlan(tasks), FakeStore(tasks))


def test_station_steps_are_listed_once_per_grid_interval():
    tasks = [FakeTask(p, s) for p, s in ((1.0, None), (2.0, 9), (3.0, 9), (4.0, 8), (12.0, 8), (13.0, 7))]
    text = "\n".join(lines(tasks[::-1]))                      # order of the plan does not matter
    assert "## Note: Betz roll-up station steps" in text
    assert "θ = 1° -> 2°: station tip line only -> 9 (prescribed wake)" in text
    assert "θ = 3° -> 4°: station 9 -> 8" in text and "θ = 12° -> 13°: station 8 -> 7" in text
    assert text.count("- θ") == 3


def test_no_note_without_a_step_or_with_the_smooth_station():
    assert lines([FakeTask(p, 8) for p in (4.0, 5.0, 6.0)]) == []
    assert lines([FakeTask(4.0, 8.2, "smooth"), FakeTask(13.0, 7.48, "smooth")]) == []
