"""wayguide.identify and wayguide.plan give what `wayguide identify` and `wayguide plan` write."""

import numpy as np
import pytest
import yaml

import wayguide
from conftest import DATA, PAPER, run_cli

ULOG = DATA / "px4-ulog" / "sample_log_small.ulg"

EXCITATION = """
name: excitation
simulation: {end: fixed_duration, duration: 30.0}
waypoints: {list: [[0, 0, 1, 0]]}
disturbances: []
guidance:
  laws: [excitation]
  excitation: {type: prbs, amplitude: [0.1, 0.1, 0.1, 0.1], prbs_hold: 1.2, seed: 1}
"""


@pytest.fixture(scope="module")
def excitation_log(tmp_path_factory):
    """The time series of a calm 30 s excitation flight, flown by the command: a log that
    determines every channel (the shipped PX4 sample hovers, so its fit is rank-deficient)."""
    out = tmp_path_factory.mktemp("excitation")
    (out / "scenario.yaml").write_text(EXCITATION)
    flown = run_cli("run", out / "scenario.yaml", "-g", "excitation", "--no-plots",
                    "--reproducible", "--out", out / "run")
    assert flown.returncode == 0, flown.stderr
    return out / "run" / "excitation" / "timeseries.csv"


def normalized(value):
    """Numbers as floats, whether PyYAML read them as numbers or (like 1e-05) as text."""
    if isinstance(value, dict):
        return {k: normalized(v) for k, v in value.items()}
    if isinstance(value, list):
        return [normalized(v) for v in value]
    if isinstance(value, bool) or value is None:
        return value
    try:
        number = float(value)
    except (TypeError, ValueError):
        return value
    return "nan" if number != number else number


def test_identify_returns_the_model_file_of_the_command(tmp_path, excitation_log):
    model = wayguide.identify(excitation_log, format="wayguide", out=tmp_path / "py")
    cli = run_cli("identify", excitation_log, "--format", "wayguide", "-q", "--out",
                  tmp_path / "cli")
    assert cli.returncode == 0, cli.stderr
    from_cli = yaml.safe_load((tmp_path / "cli" / "model.yaml").read_text())
    assert normalized(model) == normalized(from_cli)
    assert (tmp_path / "py" / "model.yaml").read_text() == (tmp_path / "cli" / "model.yaml").read_text()
    assert model["structure"] in ("paper", "feedforward", "feedforward-integral")
    assert (tmp_path / "py" / "structures.csv").read_text() == \
        (tmp_path / "cli" / "structures.csv").read_text()
    paper = wayguide.identify(excitation_log, format="wayguide", model="paper")
    assert paper["structure"] == "paper"
    assert model["channels"]["z"]["stiffness"] > 0
    feedforward = wayguide.identify(excitation_log, format="wayguide", model="feedforward")
    assert feedforward["structure"] == "feedforward"


def test_identify_with_a_disturbance_model_is_the_commands(tmp_path, excitation_log):
    model = wayguide.identify(excitation_log, format="wayguide", model="paper",
                              disturbance_sinusoids=1, disturbance_cutoff=0.5, out=tmp_path / "py")
    cli = run_cli("identify", excitation_log, "--format", "wayguide", "--model", "paper",
                  "--disturbance-sinusoids", "1", "--disturbance-cutoff", "0.5", "-q",
                  "--no-plots", "--out", tmp_path / "cli")
    assert cli.returncode == 0, cli.stderr
    assert (tmp_path / "py" / "model.yaml").read_text() == \
        (tmp_path / "cli" / "model.yaml").read_text()
    assert len(model["channels"]["x"]["disturbance_model"]["sinusoids"]) == 1
    with pytest.raises(Exception, match="disturbance_sinusoids must be in"):
        wayguide.identify(excitation_log, format="wayguide", model="paper",
                          disturbance_sinusoids=9)


def test_a_flight_with_the_identified_model(tmp_path, excitation_log):
    wayguide.identify(excitation_log, format="wayguide", out=tmp_path)
    scenario = wayguide.load_scenario(PAPER)
    scenario.set("simulation.duration", 4.0)
    scenario.set("guidance_model", {"from_file": str(tmp_path / "model.yaml")})
    flight = wayguide.run(scenario, "agsmc", timeseries=False)
    nominal = wayguide.run(PAPER, "agsmc", timeseries=False)
    assert flight.metrics["steps"] == 400
    assert flight.metrics["max_tracking_error_m"] != nominal.metrics["max_tracking_error_m"]


def test_identify_errors_are_exceptions(tmp_path):
    with pytest.raises(Exception, match="nothing.csv"):
        wayguide.identify(tmp_path / "nothing.csv")
    with pytest.raises(Exception, match="setpoint never moves"):
        wayguide.identify(ULOG)


PLACES = """
name: places
simulation: {duration: 5}
waypoints: {acceptance_radius: 0.1, heading_tolerance: 0.05}
places:
  list:
    - {name: A, position: [2, 0, 1], heading: 0}
    - {name: B, position: [0, 2, 1], heading: 0}
    - {name: C, position: [2, 2, 1.5], heading: 0.5}
environment:
  bounds: {min: [-1, -1, 0], max: [3, 3, 2.5]}
"""


def test_plan_gives_the_waypoints_of_the_command(tmp_path):
    path = tmp_path / "places.yaml"
    path.write_text(PLACES)
    waypoints = wayguide.plan(path)
    cli = run_cli("plan", path, "--no-plots", "--reproducible", "-o", tmp_path / "plan")
    assert cli.returncode == 0, cli.stderr
    mission = yaml.safe_load((tmp_path / "plan" / "mission.yaml").read_text())
    listed = np.array([[float(v) for v in w] for w in mission["waypoints"]["list"]])
    assert waypoints.shape[1] == 4 and waypoints.shape[0] >= 3
    np.testing.assert_array_equal(waypoints, listed)


def test_identify_keeps_the_solvers_log_off_the_terminal(tmp_path, capfd):
    """Ceres logs through glog, straight to file descriptor 2: in a notebook its warnings
    ("Jacobian matrix is rank deficient") landed in the cell. This short waypoint flight makes
    Ceres warn when its log is let through (the check below that it did), and identify() keeps
    it quiet, as the command does without --verbose."""
    flown = run_cli("run", "--set", "simulation.duration=12", "--no-plots", "-g", "agsmc",
                    "--out", tmp_path / "run")
    assert flown.returncode in (0, 1), flown.stderr  # 1: timed out before the last waypoint
    log = tmp_path / "run" / "agsmc" / "timeseries.csv"
    verbose = run_cli("identify", log, "--verbose", "--no-plots", "--out", tmp_path / "cli")
    assert "rank deficient" in verbose.stderr, verbose.stderr[-2000:]
    capfd.readouterr()
    wayguide.identify(log)
    err = capfd.readouterr().err
    assert "rank deficient" not in err and "InitGoogleLogging" not in err, err[-2000:]
