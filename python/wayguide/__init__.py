"""wayguide from Python: scenarios, flights, campaigns, identification, planning, and guidance
laws written in Python that fly in the same simulator as the built-in ones (docs/python.md).

    import wayguide
    scenario = wayguide.load_scenario("experiments/paper/scenario.yaml")
    scenario.set("reference.pole", 2.0)
    flight = wayguide.run(scenario, "agsmc")
    flight.metrics["rms_tracking_error_m"], flight.timeseries["r_x"]
"""

from __future__ import annotations

import csv as _csv
import json as _json
import os as _os
import tempfile as _tempfile
from typing import Any as _Any
from typing import Optional as _Optional
from typing import Tuple as _Tuple
from typing import Union as _Union

import numpy as _np

from . import _wayguide

__version__: str = _wayguide.__version__
from ._wayguide import (
    ConfigError,
    GuidanceError,
    Reference,
    Scenario,
    State,
    guidance_laws,
    load_scenario,
    paper_scenario,
)

__all__ = [
    "__version__",
    "ConfigError",
    "Flight",
    "Guidance",
    "GuidanceError",
    "Reference",
    "Scenario",
    "State",
    "campaign",
    "guidance_laws",
    "identify",
    "load_scenario",
    "paper_scenario",
    "plan",
    "run",
]


class Guidance:
    """Base class of a guidance law written in Python.

    Subclass it and implement ``update(self, time, state, reference)``, returning
    ``(position_command, heading_command)``: three numbers in metres (a numpy array, list or
    tuple) and one in radians. ``state`` has ``position``, ``velocity``, ``attitude`` (1-2-3
    angles), ``rates`` (body rates) as numpy arrays and ``heading``, ``heading_rate``;
    ``reference`` has ``position``, ``velocity``, ``acceleration`` and ``heading``,
    ``heading_rate``, ``heading_acceleration`` (the filtered reference and its derivatives), and
    ``target``, ``waypoint`` (the active waypoint). ``reset`` is called once before the first
    ``update`` of every flight. ``name`` names the law in the metrics (default: the class name).
    """

    name = None

    def reset(self, time: float, state: State, reference: Reference) -> None:
        pass

    def update(self, time: float, state: State, reference: Reference) -> _Any:
        raise NotImplementedError("a wayguide.Guidance must implement update()")

    def _wayguide_name(self):
        return str(self.name) if self.name else type(self).__name__


class Flight:
    """One flight: ``metrics`` (the keys and values of metrics.json), ``timeseries`` (a dict of
    numpy arrays named as timeseries.csv's columns), ``status`` and ``guidance``."""

    def __init__(self, raw):
        self.guidance = raw["guidance"]
        self.status = raw["status"]
        self.metrics = _json.loads(raw["metrics_json"])
        self.reason = self.metrics["reason"]
        self.timeseries = raw.get("timeseries")
        self.columns = raw.get("columns")

    def dataframe(self):
        """The time series as a pandas DataFrame (needs pandas)."""
        import pandas

        if self.timeseries is None:
            raise ValueError("this flight was run with timeseries=False")
        return pandas.DataFrame({c: self.timeseries[c] for c in self.columns})

    def __repr__(self):
        m = self.metrics
        return (
            f"<wayguide.Flight {self.guidance}: {self.status}, "
            f"{m['waypoints_reached']}/{m['waypoints_total']} waypoints, "
            f"RMS error {m['rms_tracking_error_m']} m>"
        )


PathLike = _Union[str, "_os.PathLike[str]"]


def _as_scenario(scenario: _Union[Scenario, PathLike, None]) -> Scenario:
    if isinstance(scenario, Scenario):
        return scenario
    if scenario is None:
        return paper_scenario()
    return load_scenario(_os.fspath(scenario))


def run(scenario: _Union[Scenario, PathLike, None] = None,
        guidance: _Union[str, Guidance] = "agsmc", *, timeseries: bool = True,
        reproducible: bool = False) -> Flight:
    """Flies ``scenario`` (a Scenario, a path, or None for the paper's) with ``guidance`` (a
    built-in law's name or a wayguide.Guidance object) and returns a Flight. The numbers are
    those of ``wayguide run``; ``reproducible=True`` leaves the wall-clock fields out (None), as
    ``--reproducible`` does. The GIL is released while the flight runs."""
    if not isinstance(guidance, (str, Guidance)):
        raise TypeError("guidance must be a law's name or a wayguide.Guidance object")
    return Flight(_wayguide._run(_as_scenario(scenario), guidance, timeseries, reproducible))


def _number(text):
    try:
        return float(text) if text != "" else float("nan")
    except ValueError:
        return None


def read_runs_csv(path: PathLike, as_frame: _Optional[bool] = None) -> _Any:
    """A campaign's runs.csv as a dict of numpy arrays (numbers as float64, NaN for empty cells;
    text as str), or as a pandas DataFrame (``as_frame``; default: when pandas is present)."""
    with open(path, newline="") as f:
        rows = list(_csv.reader(f))
    header, body = rows[0], rows[1:]
    columns = {}
    for i, name in enumerate(header):
        cells = [r[i] for r in body]
        numbers = [_number(c) for c in cells]
        if all(n is not None for n in numbers) and any(c != "" for c in cells):
            columns[name] = _np.array(numbers, dtype=float)
        else:
            columns[name] = _np.array(cells, dtype=str)
    if as_frame is None:
        try:
            import pandas  # noqa: F401

            as_frame = True
        except ImportError:
            as_frame = False
    if as_frame:
        import pandas

        return pandas.DataFrame(columns)
    return columns


def campaign(source: _Union[PathLike, dict], jobs: int = 2, *, quick: bool = False,
             out: _Optional[PathLike] = None, guidance: _Optional[dict] = None,
             trajectories: bool = False, as_frame: _Optional[bool] = None) -> _Any:
    """Runs a campaign (a campaign file's path, or the same as a dict; relative scenario paths in
    a dict are taken from the current folder) on ``jobs`` threads and returns its runs (runs.csv)
    as a pandas DataFrame when pandas is present, else a dict of numpy arrays.

    ``guidance`` maps method names to Python laws: a wayguide.Guidance subclass (or any callable
    returning a Guidance object), called once per run with the scenario's ``guidance.<name>``
    keys as keyword arguments. ``out`` keeps the campaign's folder (runs.csv, timing.csv,
    campaign.yaml, trajectories/); by default it is a temporary folder, removed afterwards.
    runs.csv is the same, byte for byte, for any ``jobs``."""
    laws = dict(guidance or {})
    for name, factory in laws.items():
        if not callable(factory):
            raise TypeError(f"guidance[{name!r}] must be a Guidance subclass or a factory")
    if not isinstance(source, dict):
        source = _os.fspath(source)
    if out is None:
        with _tempfile.TemporaryDirectory(prefix="wayguide-campaign-") as tmp:
            _wayguide._campaign(source, int(jobs), bool(quick), tmp, laws, bool(trajectories))
            return read_runs_csv(_os.path.join(tmp, "runs.csv"), as_frame)
    out = _os.fspath(out)
    _wayguide._campaign(source, int(jobs), bool(quick), out, laws, bool(trajectories))
    return read_runs_csv(_os.path.join(out, "runs.csv"), as_frame)


def identify(log: PathLike, format: _Optional[str] = None, model: str = "auto", *,
             delay: bool = False, lag: bool = False,
             window: _Optional[_Tuple[float, float]] = None, detect_motion: bool = True,
             validate: _Optional[PathLike] = None, out: _Optional[PathLike] = None,
             disturbance_sinusoids: _Optional[int] = None,
             disturbance_cutoff: float = 1.0) -> dict:
    """Identifies the reduced closed-loop model from a flight log, as ``wayguide identify`` does,
    and returns model.yaml as a dict (per channel x, y, z, heading: stiffness, damping, their
    standard errors and fit qualities; rho). ``format``: wayguide, csv, acsl, nanobench or ulog
    (default: ulog for .ulg, else wayguide); ``model``: auto (each structure with and without
    delay and lag, chosen by validation error), paper, feedforward or feedforward-integral;
    ``window``: (t0, t1) in the log's time, s; ``disturbance_sinusoids``: fit the gains with a
    disturbance of an offset and that many sinusoids (a closed-loop log whose guidance rejected a
    periodic disturbance; ``--disturbance-sinusoids``; None, the default: 0 to 3, chosen with the
    structure on the validation part), ``disturbance_cutoff``: the smoothing of
    d̂, Hz (``--disturbance-cutoff``). ``out`` also writes the
    folder ``wayguide identify`` writes (model.yaml, which a scenario takes as
    ``guidance_model.from_file``)."""
    if not hasattr(_wayguide, "_identify"):
        raise RuntimeError("this build has no estimators (configure with Ceres)")
    if window is not None:
        window = (float(window[0]), float(window[1]))
    if disturbance_sinusoids is not None and int(disturbance_sinusoids) < 0:
        raise ValueError(f"disturbance_sinusoids must be >= 0 or None, got {disturbance_sinusoids}")
    return _wayguide._identify(_os.fspath(log), format or "", model, bool(delay), bool(lag),
                               window, bool(detect_motion),
                               _os.fspath(validate) if validate else "",
                               _os.fspath(out) if out else "",
                               -1 if disturbance_sinusoids is None else int(disturbance_sinusoids),
                               float(disturbance_cutoff))


def plan(scenario: _Union[Scenario, PathLike]) -> _np.ndarray:
    """Orders and connects a scenario's ``places`` among its obstacles (OMPL), as
    ``wayguide plan`` does, and returns the waypoints as an (n, 4) array: x, y, z [m],
    heading [rad]."""
    if not hasattr(_wayguide, "_plan"):
        raise RuntimeError("this build has no planners (configure with OMPL)")
    return _wayguide._plan(_as_scenario(scenario))
