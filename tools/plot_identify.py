#!/usr/bin/python3
"""Figures of a `wayguide identify` folder (matplotlib).

    /usr/bin/python3 tools/plot_identify.py DIR [--formats png,pdf,svg]

reads DIR/validation.csv (measured, predicted and setpoint of each channel on the validation
part), DIR/other_flight.csv (the same on another flight, where identify had one),
DIR/disturbance.csv (the input-referred disturbance d̂) and DIR/model.yaml (the NRMSEs and ρ̂), and
writes in each of --formats (default $WAYGUIDE_FIGURE_FORMATS, else png,pdf):
  DIR/figures/position.*        measured and predicted position and heading, with the setpoint
  DIR/figures/tracking_error.*  tracking error e = q − u, measured and predicted
  DIR/figures/other_flight.*    the position on the other flight (with --validate)
  DIR/figures/disturbance.*     d̂(t) of every channel, its norm and the bound ρ̂ on the norm
  DIR/figures/disturbance_spectrum.*  the amplitude spectrum of each channel of d̂ up to the
                                disturbance cutoff, with the lines a disturbance model fitted
                                (`--disturbance-sinusoids`): count its peaks to choose N
  DIR/figures/structures.*      the validation tracking-error NRMSE of every structure that
                                `--model auto` tried (DIR/structures.csv), the chosen one marked
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import wayguide_style as style  # noqa: E402
from plot_run import load  # noqa: E402

# (model.yaml's channel, the CSV columns' suffix, unit): columns are measured_x ... setpoint_psi.
CHANNELS = [("x", "x", "m"), ("y", "y", "m"), ("z", "z", "m"), ("heading", "psi", "rad")]
MEASURED = {"color": "#1f77b4", "lw": 1.3, "label": "measured"}
PREDICTED = {"color": "#d62728", "lw": 1.1, "ls": "--", "label": "predicted"}
SETPOINT = {"color": "0.55", "lw": 0.9, "ls": ":", "label": "setpoint u"}
BAR_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd"]  # x, y, z, heading


def read_model(folder):
    """model.yaml as a dict (PyYAML), or {} where it cannot be read."""
    try:
        import yaml

        with open(os.path.join(folder, "model.yaml"), encoding="utf-8") as f:
            return yaml.safe_load(f) or {}
    except Exception:  # noqa: BLE001 - the figures do without the numbers
        return {}


def nrmse(model, channel, key):
    try:
        v = float(model["channels"][channel][key])
        return f", NRMSE {style.plain_number(v, 3)}"
    except (KeyError, TypeError, ValueError):
        return ""


def positions(d, model, title, key, folder, stem, formats):
    fig, axes = plt.subplots(4, 1, figsize=(7, 8), sharex=True)
    for ax, (c, col, unit) in zip(axes, CHANNELS):
        ax.plot(d["t"], d[f"setpoint_{col}"], **SETPOINT)
        ax.plot(d["t"], d[f"measured_{col}"], **MEASURED)
        ax.plot(d["t"], d[f"predicted_{col}"], **PREDICTED)
        ax.set_ylabel(f"{c} [{unit}]")
        ax.set_title(f"{c}{nrmse(model, c, key)}", fontsize=9, loc="left")
    axes[0].legend(loc="lower center", bbox_to_anchor=(0.5, 1.15), ncol=3, frameon=False)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(title)
    return style.finish(fig, folder, stem, formats)


def tracking_errors(d, model, folder, formats):
    fig, axes = plt.subplots(4, 1, figsize=(7, 8), sharex=True)
    for ax, (c, col, unit) in zip(axes, CHANNELS):
        u = d[f"setpoint_{col}"]
        ax.plot(d["t"], d[f"measured_{col}"] - u, **MEASURED)
        ax.plot(d["t"], d[f"predicted_{col}"] - u, **PREDICTED)
        ax.set_ylabel(f"e {c} [{unit}]")
        ax.set_title(f"{c}{nrmse(model, c, 'nrmse_tracking_error')}", fontsize=9, loc="left")
    axes[0].legend(loc="lower center", bbox_to_anchor=(0.5, 1.15), ncol=2, frameon=False)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("tracking error e = q − u on the validation part: measured and predicted")
    return style.finish(fig, folder, "tracking_error", formats)


def disturbance(d, model, folder, formats):
    fig, ax = plt.subplots(figsize=(7, 3.4))
    lines = [("gamma_x", "γx [m]", "-"), ("gamma_y", "γy [m]", "--"), ("gamma_z", "γz [m]", "-."),
             ("beta", "β [rad]", ":")]
    for key, label, ls in lines:
        if key in d:
            ax.plot(d["t"], d[key], ls=ls, lw=1.0, label=label)
    if "norm" in d:
        ax.plot(d["t"], d["norm"], color="0.6", lw=0.8, label="‖d̂‖")
    rho = model.get("rho") if isinstance(model, dict) else None
    try:
        rho = float(rho)
        ax.axhline(rho, color="black", lw=0.9, ls=(0, (5, 3)), label=f"ρ̂ = {style.plain_number(rho, 3)}")
    except (TypeError, ValueError):
        pass
    ax.set_xlabel("t [s]")
    ax.set_ylabel("d̂ [m, rad]")
    ax.legend(ncol=6, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, 1.16), frameon=False)
    fig.suptitle("input-referred disturbance d̂(t)", y=0.99)
    return style.finish(fig, folder, "disturbance", formats)


def amplitude_spectrum(t, y):
    """(ω [rad/s], amplitude) of `y(t)`, Hann-windowed, scaled so that a sinusoid of amplitude A
    reads A at its peak."""
    import numpy as np

    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    keep = np.isfinite(t) & np.isfinite(y)
    t, y = t[keep], y[keep]
    if len(t) < 8:
        return np.array([]), np.array([])
    step = (t[-1] - t[0]) / (len(t) - 1)
    window = np.hanning(len(y))
    padded = 4 * len(y)  # zero-padded: a smoother curve, not a finer resolution
    amplitude = 2.0 * np.abs(np.fft.rfft((y - y.mean()) * window, padded)) / window.sum()
    return 2.0 * np.pi * np.fft.rfftfreq(padded, step), amplitude


def disturbance_spectrum(d, model, folder, formats):
    fig, ax = plt.subplots(figsize=(7, 3.4))
    try:
        cutoff = float(model.get("disturbance_cutoff_hz", 1.0))
    except (TypeError, ValueError):
        cutoff = 1.0
    w_max = 2.0 * math.pi * cutoff * 1.5
    channels = [("gamma_x", "x", "γx [m]"), ("gamma_y", "y", "γy [m]"),
                ("gamma_z", "z", "γz [m]"), ("beta", "heading", "β [rad]")]
    fitted = False
    for (key, channel, label), colour in zip(channels, BAR_COLOURS):
        if key not in d:
            continue
        w, a = amplitude_spectrum(d["t"], d[key])
        shown = w <= w_max
        ax.plot(w[shown], a[shown], color=colour, lw=1.0, label=label)
        try:
            lines = model["channels"][channel]["disturbance_model"]["sinusoids"]
        except (KeyError, TypeError):
            lines = []
        for line in lines or []:
            try:
                ax.plot(float(line["angular_frequency"]), float(line["amplitude"]), marker="v",
                        color=colour, ms=6, ls="none")
                fitted = True
            except (KeyError, TypeError, ValueError):
                pass
    if fitted:
        ax.plot([], [], marker="v", color="0.3", ls="none", label="fitted line")
    ax.axvline(2.0 * math.pi * cutoff, color="0.6", lw=0.8, ls=":",
               label=f"cutoff {style.plain_number(cutoff, 3)} Hz")
    ax.set_xlim(0.0, w_max)
    ax.set_xlabel("ω [rad/s]")
    ax.set_ylabel("amplitude [m, rad]")
    ax.legend(ncol=6, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, 1.16), frameon=False)
    fig.suptitle("spectrum of d̂", y=0.99)
    return style.finish(fig, folder, "disturbance_spectrum", formats)


def structures(rows, folder, formats):
    """One row of bars per structure tried: each channel's validation tracking-error NRMSE."""
    fig, ax = plt.subplots(figsize=(7, 0.42 * len(rows) + 1.4))
    height = 0.8 / len(CHANNELS)
    for i, (c, col, _) in enumerate(CHANNELS):
        ys, widths = [], []
        for r, row in enumerate(rows):
            cell = row.get(f"nrmse_tracking_{col}", "")
            if cell:
                ys.append(r + (i - 1.5) * height)
                widths.append(float(cell))
        if ys:  # a channel no structure identified has no bars and no legend entry
            ax.barh(ys, widths, height=height, label=c, color=BAR_COLOURS[i])
    labels = []
    for row in rows:
        name = row["structure"]
        lines = row.get("disturbance_sinusoids", "0")
        if lines and lines != "0":
            name += f", {lines} disturbance line{'s' if lines != '1' else ''}"
        if row.get("fitted") != "1":
            name += "  (no model)"
        labels.append(("★ " if row.get("chosen") == "1" else "") + name)
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels(labels, fontsize=8)
    for tick, row in zip(ax.get_yticklabels(), rows):
        if row.get("chosen") == "1":
            tick.set_fontweight("bold")
    ax.invert_yaxis()
    ax.set_xlabel("validation tracking-error NRMSE (smaller is better)")
    ax.legend(ncol=4, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, 1.0 + 0.5 / len(rows)),
              frameon=False)
    fig.suptitle("structures and disturbance lines tried (★ chosen: most channels, smallest criterion)",
                 fontsize=9, y=0.995)
    return style.finish(fig, folder, "structures", formats)


def main(argv):
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    ap.add_argument("folder", help="a `wayguide identify` output folder")
    ap.add_argument("--formats", help="figure formats, comma-separated: png, pdf, svg")
    ap.add_argument("-q", "--quiet", action="store_true", help="no progress lines (errors still)")
    args = ap.parse_args(argv[1:])
    try:
        formats = style.figure_formats(args.formats)
    except ValueError as e:
        print(f"plot_identify.py: {e}", file=sys.stderr)
        return 2
    folder = args.folder
    validation = os.path.join(folder, "validation.csv")
    if not os.path.isfile(validation):
        print(f"plot_identify.py: no validation.csv in {folder}", file=sys.stderr)
        return 1
    style.apply_matplotlib_style(plt)
    model = read_model(folder)
    figures = os.path.join(folder, "figures")
    os.makedirs(figures, exist_ok=True)
    v = load(validation)
    steps = [("position", lambda: positions(v, model, "validation part: measured and predicted",
                                            "nrmse_position", figures, "position", formats)),
             ("tracking_error", lambda: tracking_errors(v, model, figures, formats))]
    other = os.path.join(folder, "other_flight.csv")
    if os.path.isfile(other):
        o = load(other)
        steps.append(("other_flight", lambda: positions(
            o, model, "other flight: measured and predicted", "nrmse_position_other_flight",
            figures, "other_flight", formats)))
    dist = os.path.join(folder, "disturbance.csv")
    if os.path.isfile(dist):
        dd = load(dist)
        steps.append(("disturbance", lambda: disturbance(dd, model, figures, formats)))
        steps.append(("disturbance_spectrum",
                      lambda: disturbance_spectrum(dd, model, figures, formats)))
    table = os.path.join(folder, "structures.csv")
    if os.path.isfile(table):
        with open(table, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
        if rows:
            steps.append(("structures", lambda: structures(rows, figures, formats)))
    written = style.run_steps("plot_identify.py", steps, quiet=args.quiet)
    if not args.quiet:
        print(f"plot_identify.py: wrote {len(written)} figure files to {figures}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
