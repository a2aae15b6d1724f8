"""The files the commands write, as a user's script reads them: every CSV loads with
pandas.read_csv and numpy.genfromtxt(names=True) as it is, with the column names docs/files.md
documents and a units sidecar naming the same columns; every result folder has its manifest; the
campaign.yaml saved with a campaign flies the same runs again; a few exit codes and `run --set`.

ctest runs it with WAYGUIDE_BINARY (the `wayguide` command) and WAYGUIDE_SOURCE_DIR."""

import json
import os
import pathlib
import re
import subprocess

import numpy as np
import pytest

pandas = pytest.importorskip("pandas")

SOURCE = pathlib.Path(os.environ.get("WAYGUIDE_SOURCE_DIR",
                                     pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("WAYGUIDE_BINARY", SOURCE / "build" / "wayguide"))
PAPER = SOURCE / "experiments" / "paper" / "scenario.yaml"
NAME = re.compile(r"^[a-z][a-z0-9_]*$")

EXCITATION = """
name: excitation
simulation: {end: fixed_duration, duration: 30.0}
waypoints: {list: [[0, 0, 1, 0]]}
disturbances: []
guidance:
  laws: [excitation]
  excitation: {type: prbs, amplitude: [0.1, 0.1, 0.1, 0.1], prbs_hold: 1.2, seed: 1}
"""


def wayguide(*args, cwd=None):
    return subprocess.run([str(BINARY), *map(str, args)], capture_output=True, text=True,
                          check=False, cwd=cwd)


def has(command):
    return f"  {command}" in wayguide("--help").stdout


def documented_columns():
    """docs/files.md: each `### FILE` section's column names, in the order of its tables."""
    sections, current = {}, None
    for line in (SOURCE / "docs" / "files.md").read_text(encoding="utf-8").splitlines():
        if line.startswith("### "):
            current = sections.setdefault(line[4:].strip(), [])
        elif line.startswith("## "):
            current = None
        elif current is not None and line.startswith("| `"):
            first = line.split("|")[1]
            current.extend(re.findall(r"`([^`]+)`", first))
    return sections


def section_of(path):
    """Which section of docs/files.md documents a CSV."""
    if path.parent.name == "trajectories":
        return "trajectories"
    if path.name == "other_flight.csv":
        return "validation.csv"
    if path.name == "summary.csv" and path.parent.name == "report":
        return "report summary.csv"
    return path.name


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    """One folder of each command's results (those this build has)."""
    root = tmp_path_factory.mktemp("files")
    out = {}
    laws = "agsmc,super_twisting,unsupervised"
    # With its figures and report: the plotting scripts read the files by these names.
    r = wayguide("run", PAPER, "-g", laws, "--reproducible", "-o", root / "run")
    assert r.returncode == 0, r.stderr
    assert "warning" not in r.stderr, r.stderr
    out["run"] = root / "run"
    # The measured columns: a flight with a measurement model, set on the command line.
    r = wayguide("run", PAPER, "-g", "agsmc", "--no-plots", "--set",
                 "measurement.position_noise=0.01", "--set", "simulation.duration=5",
                 "-o", root / "measured")
    assert r.returncode in (0, 1), r.stderr
    out["measured"] = root / "measured"
    if has("campaign"):
        campaign = SOURCE / "experiments" / "paper" / "campaign.yaml"
        r = wayguide("campaign", campaign, "--quick", "-j", "2", "-q", "--no-plots", "-o",
                     root / "campaign")
        assert r.returncode == 0, r.stderr
        report = subprocess.run(["/usr/bin/python3", SOURCE / "tools" / "campaign_report.py",
                                 root / "campaign", "--no-figures"], capture_output=True,
                                text=True, check=False)
        assert report.returncode == 0, report.stderr
        out["campaign"] = root / "campaign"
    if has("identify"):
        (root / "excitation.yaml").write_text(EXCITATION)
        r = wayguide("run", root / "excitation.yaml", "--no-plots", "--reproducible", "-o",
                     root / "excitation")
        assert r.returncode == 0, r.stderr
        log = root / "excitation" / "excitation" / "timeseries.csv"
        r = wayguide("identify", log, "--validate", log, "-q", "-o", root / "identify")
        assert r.returncode == 0, r.stderr
        assert "the figures were not drawn" not in r.stderr, r.stderr
        out["identify"] = root / "identify"
    if has("plan"):
        r = wayguide("plan", SOURCE / "experiments" / "forest" / "scenario.yaml", "--no-plots",
                     "--reproducible", "-q", "-o", root / "plan")
        assert r.returncode == 0, r.stderr
        out["plan"] = root / "plan"
    return out


def test_every_csv_reads_as_it_is_with_the_documented_names(folders):
    docs = documented_columns()
    csvs = sorted(p for d in folders.values() for p in d.rglob("*.csv"))
    assert len(csvs) >= 6, csvs
    kinds = set()
    for path in csvs:
        header = path.read_text(encoding="utf-8").splitlines()[0].split(",")
        assert all(NAME.match(n) for n in header), (path, header)
        frame = pandas.read_csv(path)
        assert list(frame.columns) == header, path
        table = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
        assert list(table.dtype.names) == header, path
        units = json.loads((path.parent / (path.stem + ".units.json")).read_text())
        assert list(units) == header, path
        section = section_of(path)
        kinds.add(section)
        documented = docs[section]
        if section == "report summary.csv":
            # Fixed columns, then four per metric of the tables.
            fixed = [c for c in header if not re.search(r"_(mean|std|worst|n|ci_low|ci_high)$", c)]
            assert set(fixed) <= set(documented), (path, fixed)
            continue
        if section == "timeseries.csv" and "measured_r_x" not in header:
            documented = [c for c in documented if not c.startswith("measured_")]
        assert header == documented, (path, header, documented)
    assert {"timeseries.csv", "summary.csv", "waypoints.csv"} <= kinds


def test_timeseries_units_are_those_of_the_docs(folders):
    units = json.loads((folders["run"] / "agsmc" / "timeseries.units.json").read_text())
    assert units["t"] == "s" and units["r_x"] == "m" and units["v_z"] == "m/s"
    assert units["eta_ddot_psi"] == "rad/s^2" and units["waypoint"] == "1"
    ts = np.genfromtxt(folders["run"] / "super_twisting" / "timeseries.csv", delimiter=",",
                       names=True)
    assert np.all(np.isnan(ts["kappa1"])) and ts["alpha_xy"][0] == 1.0  # α, never in κ's column


def test_every_result_folder_has_its_manifest(folders):
    for command, folder in folders.items():
        manifest = json.loads((folder / "manifest.json").read_text())
        assert manifest["wayguide"] and manifest["commit"], command
        # Which build made it: the full commit, the compiler and the libraries' versions.
        build = manifest["build"]
        assert re.fullmatch(r"[0-9a-f]{40}|unknown", build["commit"]), build
        assert isinstance(build["dirty"], bool) and build["type"] and build["compiler"], build
        assert re.fullmatch(r"\d+\.\d+\.\d+", build["libraries"]["Eigen"]), build
        if command == "plan":
            assert re.fullmatch(r"\d+\.\d+\.\d+", build["libraries"]["OMPL"]), build
        if "mpc" in manifest["guidance"]:
            assert re.fullmatch(r"\d+\.\d+\.\d+", build["libraries"]["Ipopt"]), build
        assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", manifest["created"])
        assert manifest["host"], command
        assert manifest["command_line"][0].endswith("wayguide"), manifest["command_line"]
        if command in ("run", "measured", "plan"):
            assert len(manifest["scenarios"]) == 1 and manifest["seeds"] == [1]
            assert "waypoints:" in manifest["scenarios"][0]["yaml"]
    measured = json.loads((folders["measured"] / "manifest.json").read_text())
    assert "--set" in measured["command_line"]
    assert "position_noise: 0.01" in measured["scenarios"][0]["yaml"]


def test_the_saved_campaign_flies_the_same_runs_from_its_folder(folders, tmp_path):
    if "campaign" not in folders:
        pytest.skip("no campaign command in this build")
    saved = folders["campaign"] / "campaign.yaml"
    # From another working folder: the saved file's paths hold from where it lies.
    r = wayguide("campaign", saved, "--quick", "-j", "1", "-q", "--no-plots", "-o",
                 tmp_path / "again",
                 cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "again" / "runs.csv").read_bytes() == \
        (folders["campaign"] / "runs.csv").read_bytes()


def test_a_campaign_replaces_an_earlier_campaigns_results_and_refuses_other_files(folders,
                                                                                 tmp_path):
    if "campaign" not in folders:
        pytest.skip("no campaign command in this build")
    campaign = SOURCE / "experiments" / "paper" / "campaign.yaml"
    out = tmp_path / "c"
    (out / "trajectories").mkdir(parents=True)
    (out / "trajectories" / "old__x__agsmc__seed9.csv").write_text("t\n0\n")
    (out / "runs.csv").write_text("run\n0\n")
    r = wayguide("campaign", campaign, "--quick", "-q", "--no-plots", "-o", out)
    assert r.returncode == 0, r.stderr
    assert not (out / "trajectories" / "old__x__agsmc__seed9.csv").exists()
    (out / "notes.txt").write_text("mine")
    r = wayguide("campaign", campaign, "--quick", "-q", "--no-plots", "-o", out)
    assert r.returncode == 2 and "notes.txt" in r.stderr, r.stderr
    assert (out / "notes.txt").read_text() == "mine"


def test_set_overrides_a_key_and_a_bad_value_names_it(tmp_path):
    r = wayguide("run", PAPER, "-g", "unsupervised", "--no-plots", "--set",
                 "simulation.duration=2", "-o", tmp_path / "short")
    assert r.returncode in (0, 1), r.stderr
    metrics = json.loads((tmp_path / "short" / "unsupervised" / "metrics.json").read_text())
    assert metrics["flight_time_s"] == pytest.approx(2.0, abs=0.011)
    r = wayguide("run", PAPER, "--no-plots", "--set", "vehicle.mass=-1", "-o", tmp_path / "bad")
    assert r.returncode == 2
    assert "vehicle.mass" in r.stderr and "--set vehicle.mass=-1" in r.stderr, r.stderr
    assert not (tmp_path / "bad").exists()
    r = wayguide("run", PAPER, "--no-plots", "--set", "no_such_section.key=1", "-o",
                 tmp_path / "bad")
    assert r.returncode == 2 and "no_such_section" in r.stderr, r.stderr
    # An empty value is an error, not the default kept without a word.
    for empty in ("guidance.agsmc.gamma=", "guidance.agsmc.gamma=  "):
        r = wayguide("run", PAPER, "--no-plots", "--set", empty, "-o", tmp_path / "bad")
        assert r.returncode == 2, r.stderr
        assert "the value is empty" in r.stderr and empty.strip() in r.stderr, r.stderr
        assert not (tmp_path / "bad").exists()


def test_exit_codes(tmp_path):
    assert wayguide("--help").returncode == 0
    assert wayguide("run", "--help").returncode == 0
    assert wayguide("run", "--no-such-option").returncode == 2
    assert wayguide("run", tmp_path / "missing.yaml").returncode == 2
    assert wayguide().returncode == 2
    # A flight that does not complete: 1, with its results written.
    scenario = SOURCE / "experiments" / "global_term" / "scenario.yaml"
    r = wayguide("run", scenario, "-g", "asmc", "--no-plots", "-o", tmp_path / "diverged")
    assert r.returncode == 1, r.stderr
    assert "did not complete" in r.stderr
    assert (tmp_path / "diverged" / "asmc" / "metrics.json").exists()


def test_results_go_to_stdout_and_diagnostics_to_stderr(tmp_path):
    r = wayguide("run", PAPER, "-g", "unsupervised", "--no-plots", "-o", tmp_path / "o")
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("unsupervised\tcompleted\t"), r.stdout
    assert "writing to" in r.stderr
    q = wayguide("run", PAPER, "-g", "unsupervised", "--no-plots", "-q", "-o", tmp_path / "o")
    assert q.returncode == 0 and q.stdout == "" and q.stderr == "", q.stderr
    # -q silences the plotting script's progress too (its figures are still drawn).
    p = wayguide("run", PAPER, "-g", "unsupervised", "-q", "-o", tmp_path / "p")
    assert p.returncode == 0 and p.stdout == "" and p.stderr == "", p.stderr
    assert (tmp_path / "p" / "report.html").exists()


def test_the_default_folder_is_named_after_the_scenario(tmp_path):
    r = wayguide("run", SOURCE / "experiments" / "global_term" / "scenario.yaml", "-g",
                 "agsmc", "--no-plots", "--set", "simulation.duration=1", cwd=tmp_path)
    assert r.returncode in (0, 1), r.stderr
    assert (tmp_path / "results" / "global_term" / "agsmc" / "metrics.json").exists()
