"""Bad input from Python: the scenario file's errors (file:line: key) as wayguide.ConfigError with
the command's message; a Python exception inside a law ends the flight with its message."""

import numpy as np
import pytest

import wayguide
from conftest import PAPER, run_cli


def test_a_bad_file_gives_the_commands_message(tmp_path):
    text = PAPER.read_text().replace("pole: 1.0", "pole: -1.0")
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    line = next(i for i, t in enumerate(text.splitlines(), 1) if "pole: -1.0" in t)
    with pytest.raises(wayguide.ConfigError) as error:
        wayguide.load_scenario(bad)
    message = str(error.value)
    assert message.startswith(f"{bad}:{line}: ") and "reference.pole" in message, message
    cli = run_cli("run", bad, "--no-plots", "-o", tmp_path / "out")
    assert cli.returncode == 2
    assert cli.stderr.strip() == f"wayguide: error: {message}"
    assert isinstance(error.value, ValueError)


def test_set_validates_and_leaves_the_scenario_unchanged_on_error():
    scenario = wayguide.load_scenario(PAPER)
    before = scenario.yaml
    with pytest.raises(wayguide.ConfigError, match="reference.pole"):
        scenario.set("reference.pole", -2.0)
    with pytest.raises(wayguide.ConfigError, match="reference.no_such_key"):
        scenario.set("reference.no_such_key", 1.0)
    with pytest.raises(wayguide.ConfigError):
        scenario.set("waypoints.list.9.0", 1.0)  # no tenth waypoint
    assert scenario.yaml == before
    scenario.set("waypoints.list.0", np.array([0.0, 0.0, 1.5, 0.0]))
    np.testing.assert_array_equal(scenario.waypoints[0], [0.0, 0.0, 1.5, 0.0])
    assert scenario.get("waypoints.list.0") == [0.0, 0.0, 1.5, 0.0]


def test_a_value_nested_without_bound_or_holding_itself_is_a_value_error():
    # Each of these once overflowed the stack and took the interpreter down (SIGSEGV).
    scenario = wayguide.load_scenario(PAPER)
    before = scenario.yaml
    deep = []
    for _ in range(100_000):
        deep = [deep]
    with pytest.raises(ValueError, match=r"^waypoints\.list\[0\]\[0\].*nested more than 64 levels"):
        scenario.set("waypoints.list", deep)
    itself = [[0.0, 0.0, 1.0, 0.0]]
    itself.append(itself)
    with pytest.raises(ValueError, match=r"^waypoints\.list\[1\]: contains itself"):
        scenario.set("waypoints.list", itself)
    campaign = {"name": "loop"}
    campaign["again"] = campaign
    with pytest.raises(ValueError, match=r"^campaign\.again: contains itself"):
        wayguide.campaign(campaign)
    assert scenario.yaml == before
    # A list used twice side by side is not a cycle.
    row = [1.0, 2.0, 1.0, 0.0]
    scenario.set("waypoints.list", [row, row])
    assert scenario.get("waypoints.list") == [row, row]


def test_a_missing_file_is_an_error(tmp_path):
    with pytest.raises(wayguide.ConfigError, match="nothing.yaml"):
        wayguide.load_scenario(tmp_path / "nothing.yaml")


class Raises(wayguide.Guidance):
    def update(self, time, state, reference):
        if time >= 1.0:
            raise ValueError("the law gave up")
        return reference.position, reference.heading


class ReturnsNonsense(wayguide.Guidance):
    def update(self, time, state, reference):
        return "north"


class ReturnsNaN(wayguide.Guidance):
    def update(self, time, state, reference):
        return [np.nan, 0.0, 1.0], 0.0


def test_an_exception_in_update_ends_the_flight_with_its_message(short_paper):
    scenario, _ = short_paper
    with pytest.raises(wayguide.GuidanceError) as error:
        wayguide.run(scenario, Raises())
    message = str(error.value)
    assert "guidance 'Raises': update() raised at t = 1 s" in message, message
    assert "ValueError: the law gave up" in message
    assert "test_errors.py" in message  # the traceback's frames
    # The interpreter is fine afterwards, and so is the next flight.
    assert wayguide.run(scenario, "unsupervised", timeseries=False).metrics["steps"] == 600


def test_a_wrong_return_value_is_a_clear_error(short_paper):
    scenario, _ = short_paper
    with pytest.raises(wayguide.GuidanceError, match=r"must return \(position_command"):
        wayguide.run(scenario, ReturnsNonsense())


def test_a_non_finite_command_ends_the_run_as_diverged(short_paper):
    scenario, _ = short_paper
    flight = wayguide.run(scenario, ReturnsNaN())
    assert flight.status == "diverged"
    assert "non-finite command at t = 0 s" in flight.reason


def test_guidance_must_be_a_name_or_a_law(short_paper):
    scenario, _ = short_paper
    with pytest.raises(TypeError):
        wayguide.run(scenario, object())
