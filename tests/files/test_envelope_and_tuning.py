"""The envelope experiment and the tuning protocol as a user runs them: the quick envelope
campaign turned into maps and a table whose numbers are the runs' own, and the tuning protocol's
quick mode writing a table and tuned scenario files that `wayguide run` flies.

ctest runs it with WAYGUIDE_BINARY (the `wayguide` command) and WAYGUIDE_SOURCE_DIR."""

import csv
import os
import pathlib
import re
import subprocess
import sys

import pytest

SOURCE = pathlib.Path(os.environ.get("WAYGUIDE_SOURCE_DIR",
                                     pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("WAYGUIDE_BINARY", SOURCE / "build" / "wayguide"))
PYTHON = "/usr/bin/python3"


def run(*args):
    done = subprocess.run([str(a) for a in args], capture_output=True, text=True, check=False)
    return done


def test_envelope_maps_and_table_are_the_runs_own(tmp_path):
    flown = run(BINARY, "campaign", SOURCE / "experiments/envelope/campaign.yaml", "--quick",
                "--no-plots", "--progress", "never", "-o", tmp_path / "c")
    assert flown.returncode in (0, 1), flown.stderr  # 1: some runs do not complete
    out = tmp_path / "maps"
    drawn = run(PYTHON, SOURCE / "tools/plot_envelope.py", tmp_path / "c", "--out", out,
                "--formats", "png")
    assert drawn.returncode == 0, drawn.stderr
    runs = list(csv.DictReader(open(tmp_path / "c" / "runs.csv", encoding="utf-8")))
    laws = sorted({r["guidance"] for r in runs})
    # The table: one row per law; the initial velocity's column is the share of its runs there
    # that complete, computed here from runs.csv.
    table = (out / "envelope.md").read_text(encoding="utf-8").splitlines()
    header = [c.strip() for c in table[0].strip("|").split("|")]
    column = header.index("initial velocity (% complete)")
    rows = {}
    for line in table[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        rows[cells[0].strip("`")] = cells
    assert sorted(rows) == laws
    for law in laws:
        mine = [r for r in runs if r["guidance"] == law and r["setting"].startswith("v_")]
        done = sum(r["status"] == "completed" for r in mine)
        assert rows[law][column] == f"{100 * done / len(mine):.0f}", law
    # envelope.csv agrees with runs.csv cell by cell.
    cells = list(csv.DictReader(open(out / "envelope.csv", encoding="utf-8")))
    assert sum(int(c["runs"]) for c in cells) == len(runs)
    for c in cells:
        mine = [r for r in runs if r["guidance"] == c["guidance"] and
                r["setting"] == f"{c['axis']}={c['value']}"]
        assert int(c["completed"]) == sum(r["status"] == "completed" for r in mine)
    for name in ("success_velocity.png", "error_velocity.png", "success_start.png",
                 "success_disturbance.png"):
        assert (out / name).stat().st_size > 10000, name


def test_envelope_refuses_a_folder_without_runs(tmp_path):
    drawn = run(PYTHON, SOURCE / "tools/plot_envelope.py", tmp_path, "--out", tmp_path / "o")
    assert drawn.returncode != 0
    assert "runs.csv" in drawn.stderr


def test_tuning_protocol_writes_a_table_and_scenarios_that_fly(tmp_path):
    out = tmp_path / "tuning"
    tuned = run(PYTHON, SOURCE / "experiments/tuning/tune.py", "--quick", "--laws",
                "agsmc,smc_fixed", "--wayguide", BINARY, "--out", out, "-j", "2")
    assert tuned.returncode == 0, tuned.stderr
    table = (out / "tables.md").read_text(encoding="utf-8")
    for law in ("agsmc", "smc_fixed"):
        assert re.search(rf"^\| `{law}` \| \d+ % \|", table, re.M), table
        scenario = out / "tuned" / f"{law}.yaml"
        flown = run(BINARY, "run", scenario, "--no-plots", "-o", tmp_path / f"run_{law}")
        assert flown.returncode in (0, 1), flown.stderr
        assert (tmp_path / f"run_{law}" / law / "metrics.json").exists()
    # The same search gives the same table: the protocol is seeded.
    again = run(PYTHON, SOURCE / "experiments/tuning/tune.py", "--quick", "--laws",
                "agsmc,smc_fixed", "--wayguide", BINARY, "--out", tmp_path / "again", "-j", "1")
    assert again.returncode == 0, again.stderr
    assert (tmp_path / "again" / "tables.md").read_text(encoding="utf-8") == table


def test_tuning_protocol_names_an_unknown_law(tmp_path):
    done = run(PYTHON, SOURCE / "experiments/tuning/tune.py", "--quick", "--laws", "agsmcc",
               "--wayguide", BINARY, "--out", tmp_path)
    assert done.returncode != 0
    assert "agsmcc not in" in done.stderr
