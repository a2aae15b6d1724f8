"""One writer per results folder: while another process holds a folder's lock (.NAME.lock beside
it, flock), run, campaign and identify are refused at once with exit 2, naming the holder, and
leave the folder as it was; once the holder lets go, the same command runs."""

import fcntl
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("WAYGUIDE_SOURCE_DIR",
                                     pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("WAYGUIDE_BINARY", SOURCE / "build" / "wayguide"))
CAMPAIGN = SOURCE / "experiments" / "paper" / "campaign.yaml"


def wayguide(*args):
    return subprocess.run([str(BINARY), *map(str, args)], capture_output=True, text=True,
                          check=False)


def commands(out, log):
    return {
        "run": ["run", "--set", "simulation.duration=2", "--no-plots", "-o", out],
        "campaign": ["campaign", CAMPAIGN, "--quick", "--no-plots", "-j", "1", "-o", out],
        "identify": ["identify", log, "--model", "paper", "--no-plots", "-o", out],
    }


@pytest.fixture(scope="module")
def log(tmp_path_factory):
    """A short wayguide time series to identify from."""
    out = tmp_path_factory.mktemp("log") / "flight"
    done = wayguide("run", "--set", "simulation.duration=12", "--no-plots", "-g", "agsmc", "-o",
                    out)
    assert done.returncode in (0, 1), done.stderr  # 1: timed out before the last waypoint
    return out / "agsmc" / "timeseries.csv"


@pytest.mark.parametrize("command", ["run", "campaign", "identify"])
def test_a_folder_another_process_writes_is_refused_at_once(tmp_path, log, command):
    out = tmp_path / "results"
    out.mkdir()
    (out / "kept.txt").write_text("the holder's")
    lock = tmp_path / ".results.lock"
    with open(lock, "w", encoding="utf-8") as holder:
        fcntl.flock(holder, fcntl.LOCK_EX | fcntl.LOCK_NB)
        holder.write("wayguide campaign (pid 4242)\n")
        holder.flush()
        refused = wayguide(*commands(out, log)[command])
        assert refused.returncode == 2, refused.stderr
        assert "is being written by wayguide campaign (pid 4242)" in refused.stderr, \
            refused.stderr
        assert sorted(p.name for p in out.iterdir()) == ["kept.txt"]
    # Let go: the command runs (into a fresh folder, since kept.txt is not its own).
    fresh = tmp_path / "fresh"
    done = wayguide(*commands(fresh, log)[command])
    assert done.returncode in (0, 1), done.stderr
    assert (fresh / "manifest.json").exists()
    assert not (tmp_path / ".fresh.lock").exists()  # removed by its holder when done


def test_two_campaigns_started_together_never_mix_one_folder(tmp_path):
    out = tmp_path / "both"
    args = [str(BINARY), "campaign", str(CAMPAIGN), "--quick", "--no-plots", "-j", "1", "-o",
            str(out)]
    first = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    second = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    results = [(p.wait(), p.stderr.read()) for p in (first, second)]
    codes = sorted(rc for rc, _ in results)
    # Either the second was refused while the first ran, or the first was done before the second
    # took the folder (and replaced its results whole): never two at once.
    if codes[1] == 2:
        assert any("is being written by wayguide campaign" in e for _, e in results), results
    else:
        assert codes == [0, 0] or codes == [0, 1] or codes == [1, 1], results
    runs = (out / "runs.csv").read_text().splitlines()
    assert len(runs) == len(set(runs))


def _files(folder):
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())


def test_an_identify_killed_at_any_point_leaves_the_old_folder_or_the_whole_new_one(tmp_path, log):
    import signal
    import time

    out = tmp_path / "ident"
    old = wayguide("identify", log, "--model", "paper", "-o", out)
    assert old.returncode == 0, old.stderr
    old_files, old_model = _files(out), (out / "model.yaml").read_text()
    new_args = [str(BINARY), "identify", str(log), "--model", "feedforward", "-o", str(out)]
    started = time.monotonic()
    whole = subprocess.run(new_args, capture_output=True, text=True, check=False)
    took = time.monotonic() - started
    assert whole.returncode == 0, whole.stderr
    new_files, new_model = _files(out), (out / "model.yaml").read_text()
    assert new_model != old_model
    outcomes = set()
    for fraction in (0.2, 0.5, 0.8, 0.95):
        # Back to the old identification, then the new one killed part of the way.
        redo = wayguide("identify", log, "--model", "paper", "-o", out)
        assert redo.returncode == 0, redo.stderr
        p = subprocess.Popen(new_args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(fraction * took)
        p.send_signal(signal.SIGKILL)
        p.wait()
        model = (out / "model.yaml").read_text()
        if model == old_model:
            assert _files(out) == old_files, fraction
            outcomes.add("old")
        else:
            assert model == new_model and _files(out) == new_files, fraction
            outcomes.add("new")
    assert "old" in outcomes  # the kills did interrupt identifications
