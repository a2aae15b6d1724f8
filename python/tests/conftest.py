"""Shared fixtures of the Python tests. ctest sets PYTHONPATH (build/python), WAYGUIDE_BINARY (the
`wayguide` command) and WAYGUIDE_SOURCE_DIR; without them the paths of a build in build/ are
assumed."""

import csv
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("WAYGUIDE_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("WAYGUIDE_BINARY", SOURCE_DIR / "build" / "wayguide"))
if "PYTHONPATH" not in os.environ:
    sys.path.insert(0, str(SOURCE_DIR / "build" / "python"))

PAPER = SOURCE_DIR / "experiments" / "paper" / "scenario.yaml"
DATA = SOURCE_DIR / "tests" / "data"


def run_cli(*args):
    """Runs the `wayguide` command; returns the completed process (text)."""
    return subprocess.run([str(BINARY), *map(str, args)], capture_output=True, text=True,
                          check=False)


def read_timeseries_csv(path):
    """timeseries.csv as (column names, dict of float arrays; an empty cell is NaN)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    cols = {name: np.array([float(r[i]) if r[i] != "" else np.nan for r in rows[1:]])
            for i, name in enumerate(header)}
    return header, cols


@pytest.fixture
def short_paper(tmp_path):
    """The paper's scenario flown for 6 s (both ways of running it read this file)."""
    import wayguide

    scenario = wayguide.load_scenario(PAPER)
    scenario.set("simulation.duration", 6.0)
    path = tmp_path / "scenario.yaml"
    path.write_text(scenario.yaml)
    return wayguide.load_scenario(path), path
