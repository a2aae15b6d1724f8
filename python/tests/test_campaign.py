"""Campaigns from Python: a dict or a file, Python laws as methods, the same runs.csv bytes for
one and two threads."""

import numpy as np
import pytest

import wayguide
from conftest import PAPER, SOURCE_DIR


class Offset(wayguide.Guidance):
    """The unsupervised law with the command raised by `offset` metres."""

    def __init__(self, offset=0.0):
        self.offset = float(offset)

    def update(self, time, state, reference):
        return reference.position + np.array([0.0, 0.0, self.offset]), reference.heading


def small_campaign():
    return {
        "name": "python_test",
        "scenarios": [str(PAPER)],
        "methods": ["unsupervised", "offset", "agsmc"],
        "seeds": [1, 2],
        "settings": [
            {"name": "paper"},
            {"name": "wind", "set": {"disturbances": [
                {"type": "dryden", "level": "light", "mean_wind": [1.0, 0.0, 0.0]}]}},
            {"sweep": {"name": "offset", "path": "guidance.offset.offset",
                       "values": [0, 0.05]}},
        ],
        "quick": {"duration": 3},
    }


def test_runs_are_the_same_bytes_for_one_and_two_threads(tmp_path):
    laws = {"offset": Offset}
    one = wayguide.campaign(small_campaign(), jobs=1, quick=True, out=tmp_path / "one",
                            guidance=laws)
    two = wayguide.campaign(small_campaign(), jobs=2, quick=True, out=tmp_path / "two",
                            guidance=laws)
    assert (tmp_path / "one" / "runs.csv").read_bytes() == (tmp_path / "two" / "runs.csv").read_bytes()
    assert len(one) == 4 * 3 * 2 and len(two) == len(one)
    assert set(one["status"]) <= {"completed", "timed_out"}


def test_a_python_law_in_a_campaign_flies_as_the_built_in_one(tmp_path):
    runs = wayguide.campaign(small_campaign(), jobs=2, quick=True, guidance={"offset": Offset},
                             as_frame=False)
    method, setting = runs["guidance"], runs["setting"]
    numbers = [c for c, v in runs.items() if v.dtype == float and c not in ("run",)]
    for s in ("paper", "wind", "offset=0"):
        builtin = (method == "unsupervised") & (setting == s)
        python = (method == "offset") & (setting == s)
        assert builtin.sum() == 2 and python.sum() == 2
        for c in numbers:
            np.testing.assert_array_equal(runs[c][python], runs[c][builtin], err_msg=f"{s} {c}")
    raised = (method == "offset") & (setting == "offset=0.05")
    level = (method == "offset") & (setting == "offset=0")
    # The sweep's value reaches the law's constructor: the raised command flies another path.
    assert (runs["rms_tracking_error_m"][raised] != runs["rms_tracking_error_m"][level]).all()


def test_a_dataframe_when_pandas_is_present():
    pandas = pytest.importorskip("pandas")
    runs = wayguide.campaign(small_campaign(), jobs=2, quick=True, guidance={"offset": Offset})
    assert isinstance(runs, pandas.DataFrame)
    assert list(runs.columns)[:3] == ["run", "scenario", "setting"]


def test_an_exception_in_a_campaign_law_is_the_runs_reason():
    class Fails(wayguide.Guidance):
        def update(self, time, state, reference):
            raise RuntimeError("no command today")

    c = small_campaign()
    c["methods"] = ["fails"]
    runs = wayguide.campaign(c, jobs=2, quick=True, guidance={"fails": Fails}, as_frame=False)
    assert set(runs["status"]) == {"error"}
    assert all("RuntimeError: no command today" in r for r in runs["reason"])


def test_a_bad_campaign_is_a_config_error():
    c = small_campaign()
    c["methods"] = ["no_such_law"]
    with pytest.raises(wayguide.ConfigError, match="no_such_law"):
        wayguide.campaign(c, quick=True)
    c = small_campaign()
    c["methods"] = ["unsupervised"]
    c["settings"] = [{"name": "bad", "set": {"reference.pole": -1}}]
    with pytest.raises(wayguide.ConfigError, match="reference.pole"):
        wayguide.campaign(c, quick=True)
    c["settings"] = [{"name": "paper"}]
    c["methods"] = ["offset"]

    def broken_factory(**params):
        raise KeyError("no such gain")

    with pytest.raises(wayguide.ConfigError, match="no such gain"):
        wayguide.campaign(c, quick=True, guidance={"offset": broken_factory})


def test_a_campaign_file_runs_in_quick_mode():
    runs = wayguide.campaign(SOURCE_DIR / "experiments" / "paper" / "campaign.yaml", jobs=2,
                             quick=True, as_frame=False)
    assert {"agsmc", "unsupervised"} <= set(runs["guidance"])
    assert (runs["flight_time_s"] <= 10.0).all()
