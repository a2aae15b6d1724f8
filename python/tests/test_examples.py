"""The three scripts of examples/ run (in their quick form) and print their tables."""

import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR


@pytest.mark.parametrize("script, expect", [
    ("sweep.py", "| 1.0 |"),
    ("python_law.py", "| error_feedback |"),
    ("identify_and_fly.py", "| identified |"),
])
def test_example_runs(script, expect):
    env = dict(os.environ)
    if "PYTHONPATH" not in env:
        env["PYTHONPATH"] = str(SOURCE_DIR / "build" / "python")
    result = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / script), "--quick"],
                            capture_output=True, text=True, env=env, check=False)
    assert result.returncode == 0, result.stderr
    assert expect in result.stdout, result.stdout
