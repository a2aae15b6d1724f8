"""The columns of a run's timeseries.csv as the figures read them (plot_run.py and
report_html.py): a column that a flight lacks reads as NaN, and which adaptive gains a law has."""
import numpy as np


def column(d, name):
    """Column `name` of the run `d` ({column: array}), NaN where the flight lacks it."""
    return d[name] if name in d else np.full(len(d["t"]), np.nan)


def defined(a):
    """Whether the array has a number that is not NaN."""
    return a.size and not np.all(np.isnan(a))


def gain_kind(d):
    """'kappa' (switching gains κ), 'alpha' (super-twisting's α) or None."""
    if defined(column(d, "kappa1")):
        return "kappa"
    if defined(column(d, "alpha_xy")):
        return "alpha"
    return None


# (column, label, unit) of each kind of adaptive gain.
GAIN_COLUMNS = {
    "kappa": [("kappa1", "κ1 (x–y)", "m/s²"), ("kappa2", "κ2 (z)", "m/s²"),
              ("kappa3", "κ3 (ψ)", "rad/s²")],
    "alpha": [("alpha_xy", "α (x–y)", "m^(1/2)/s^(3/2)"), ("alpha_z", "α (z)", "m^(1/2)/s^(3/2)"),
              ("alpha_psi", "α (ψ)", "rad^(1/2)/s^(3/2)")],
}
