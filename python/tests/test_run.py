"""wayguide.run against `wayguide run`: the same scenario and law give the same numbers, bit for
bit, in metrics.json and timeseries.csv; a Python copy of the unsupervised law flies exactly as
the built-in one."""

import json

import numpy as np
import pytest

import wayguide
from conftest import PAPER, read_timeseries_csv, run_cli


def cli_flight(scenario_path, law, out):
    result = run_cli("run", scenario_path, "-g", law, "--reproducible", "--no-plots", "-o", out)
    metrics = json.loads((out / law / "metrics.json").read_text())
    # Exit 0 when the flight completed, 1 when it ran but did not (the exit-code table).
    assert result.returncode == (0 if metrics["status"] == "completed" else 1), result.stderr
    header, series = read_timeseries_csv(out / law / "timeseries.csv")
    return metrics, header, series


def assert_same_series(flight, header, series):
    assert flight.columns == header
    assert list(flight.timeseries) == header
    for name in header:
        np.testing.assert_array_equal(flight.timeseries[name], series[name], err_msg=name)


@pytest.mark.parametrize("law", ["agsmc", "unsupervised"])
def test_run_gives_the_numbers_of_the_command(tmp_path, law):
    metrics, header, series = cli_flight(PAPER, law, tmp_path)
    flight = wayguide.run(wayguide.load_scenario(PAPER), law, reproducible=True)
    assert flight.metrics == metrics
    assert flight.status == "completed"
    assert flight.metrics["steps"] == 4000
    assert_same_series(flight, header, series)


def test_the_built_in_paper_scenario_is_the_file():
    a = wayguide.run(wayguide.paper_scenario(), "agsmc", reproducible=True, timeseries=False)
    b = wayguide.run(PAPER, "agsmc", reproducible=True, timeseries=False)
    assert a.metrics == b.metrics


def test_an_edited_scenario_flies_as_the_command_flies_its_file(tmp_path):
    scenario = wayguide.load_scenario(PAPER)
    scenario.set("reference.pole", 2.0)
    scenario.set("disturbances.0.force.amplitude", [0.3, 0.1, 0.2])
    assert scenario.get("reference.pole") == 2.0
    path = tmp_path / "edited.yaml"
    path.write_text(scenario.yaml)
    metrics, header, series = cli_flight(path, "agsmc", tmp_path / "out")
    flight = wayguide.run(scenario, "agsmc", reproducible=True)
    unedited = wayguide.run(PAPER, "agsmc", reproducible=True, timeseries=False)
    for key in ("scenario",):
        metrics.pop(key), flight.metrics.pop(key)  # the file's name is the scenario's name
    assert flight.metrics == metrics
    assert flight.metrics["rms_tracking_error_m"] != unedited.metrics["rms_tracking_error_m"]
    assert_same_series(flight, header, series)


class PythonUnsupervised(wayguide.Guidance):
    name = "python_unsupervised"

    def update(self, time, state, reference):
        return reference.position, reference.heading


def test_python_copy_of_unsupervised_gives_its_metrics_exactly():
    scenario = wayguide.load_scenario(PAPER)
    builtin = wayguide.run(scenario, "unsupervised", reproducible=True)
    python = wayguide.run(scenario, PythonUnsupervised(), reproducible=True)
    assert python.guidance == "python_unsupervised"
    assert python.metrics.pop("guidance") == "python_unsupervised"
    assert builtin.metrics.pop("guidance") == "unsupervised"
    assert python.metrics == builtin.metrics
    for name in builtin.columns:
        np.testing.assert_array_equal(python.timeseries[name], builtin.timeseries[name])


def test_a_python_law_sees_the_state_the_simulator_logs(short_paper):
    scenario, _ = short_paper
    seen = []

    class Recorder(wayguide.Guidance):
        def reset(self, time, state, reference):
            seen.clear()

        def update(self, time, state, reference):
            seen.append((time, *state.position, *state.velocity, *state.attitude, *state.rates,
                         *reference.position, reference.heading, *reference.velocity,
                         reference.heading_rate, *reference.acceleration,
                         reference.heading_acceleration, reference.waypoint + 1))
            return reference.position + np.array([0.0, 0.0, 0.01]), reference.heading

    flight = wayguide.run(scenario, Recorder())
    assert flight.guidance == "Recorder"
    got = np.array(seen)
    names = ["t", "r_x", "r_y", "r_z", "v_x", "v_y", "v_z", "alpha1", "alpha2", "alpha3", "w_x",
             "w_y", "w_z", "eta_x", "eta_y", "eta_z", "eta_psi", "eta_dot_x", "eta_dot_y",
             "eta_dot_z", "eta_dot_psi", "eta_ddot_x", "eta_ddot_y", "eta_ddot_z", "eta_ddot_psi",
             "waypoint"]
    assert got.shape == (600, len(names))
    for i, name in enumerate(names):
        np.testing.assert_array_equal(got[:, i], flight.timeseries[name], err_msg=name)
    np.testing.assert_array_equal(flight.timeseries["command_z"],
                                  flight.timeseries["eta_z"] + 0.01)
    assert np.abs(flight.timeseries["alpha1"]).max() > 0  # the disturbance tilts it


def test_a_law_object_flies_again_after_reset(short_paper):
    scenario, _ = short_paper
    law = PythonUnsupervised()
    a = wayguide.run(scenario, law, reproducible=True, timeseries=False)
    b = wayguide.run(scenario, law, reproducible=True, timeseries=False)
    assert a.metrics == b.metrics


def test_unknown_law_is_a_config_error():
    with pytest.raises(wayguide.ConfigError, match="unknown guidance law 'no_such_law'"):
        wayguide.run(PAPER, "no_such_law")
    assert "agsmc" in wayguide.guidance_laws()


def test_the_version_is_the_commands_and_the_distributions():
    import importlib.metadata

    from conftest import run_cli

    cli = run_cli("--version")
    assert cli.stdout.split()[1] == wayguide.__version__
    assert importlib.metadata.version("wayguide") == wayguide.__version__
    # The functions say what they take: help() and editors read these.
    assert wayguide.run.__annotations__["reproducible"] == "bool"
    assert "PathLike" in wayguide.identify.__annotations__["log"]
