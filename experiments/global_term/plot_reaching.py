#!/usr/bin/python3
"""σ(t), s(t) and κ(t) over the first seconds of flights that start off their reference.

    experiments/global_term/plot_reaching.py LABEL=TIMESERIES.csv [LABEL=...] --out FIG.png
        [--seconds 8] [--C 1 1 1]

Each TIMESERIES.csv is a `wayguide run` time series (DIR/<guidance>/timeseries.csv). The top row
shows the sliding variables σ of eqs (14)–(15), computed here from the logged position, velocity
and reference with the laws' C (default C1 = diag(1, 1), C2 = 1): σ1 = C1 (r − η)_{x,y} + (v − η̇)_{x,y},
σ2 = C2 (r − η)_z + (v − η̇)_z, as ‖σ1‖ and |σ2|; the middle row the law's own s, which for the
AGSMC is σ − e^{−λt} σ(0) (zero at t = 0: no reaching phase) and for the ASMC is σ itself; the
bottom row the switching gains κ1 and κ2. The last line of the figure's title gives each law's
status from its metrics.json, when one lies beside the time series.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.genfromtxt(path, delimiter=",", skip_header=1, missing_values="", filling_values=np.nan)
    if data.ndim == 1:
        data = data.reshape(1, -1)
    return {h.split("[")[0]: data[:, i] for i, h in enumerate(header)}


def status_of(path):
    try:
        with open(os.path.join(os.path.dirname(path), "metrics.json")) as f:
            m = json.load(f)
        rms = m.get("rms_tracking_error_m")
        return f"{m.get('status', '?')}, RMS {rms:.3g} m" if isinstance(rms, float) else m.get("status", "?")
    except (OSError, ValueError):
        return ""


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("series", nargs="+", help="LABEL=path/to/timeseries.csv")
    ap.add_argument("--out", required=True, help="figure to write (.png)")
    ap.add_argument("--seconds", type=float, default=8.0, help="time span shown, s")
    ap.add_argument("--C", type=float, nargs=3, default=[1.0, 1.0, 1.0], metavar=("C1x", "C1y", "C2"))
    args = ap.parse_args(argv)

    fig, axes = plt.subplots(3, 2, figsize=(10, 7.5), sharex=True)
    notes = []
    for item in args.series:
        if "=" not in item:
            print(f"plot_reaching: '{item}' is not LABEL=PATH", file=sys.stderr)
            return 2
        label, path = item.split("=", 1)
        if not os.path.exists(path):
            print(f"plot_reaching: {path} does not exist", file=sys.stderr)
            return 2
        d = load(path)
        keep = d["t"] <= args.seconds
        t = d["t"][keep]
        ex = [d[f"r_{a}"][keep] - d[f"eta_{a}"][keep] for a in "xyz"]
        ev = [d[f"v_{a}"][keep] - d[f"eta_dot_{a}"][keep] for a in "xyz"]
        sigma1 = np.hypot(args.C[0] * ex[0] + ev[0], args.C[1] * ex[1] + ev[1])
        sigma2 = np.abs(args.C[2] * ex[2] + ev[2])
        s1 = np.hypot(d["s1_x"][keep], d["s1_y"][keep])
        s2 = np.abs(d["s2"][keep])
        line, = axes[0][0].plot(t, sigma1, lw=1.2, label=label)
        axes[0][1].plot(t, sigma2, lw=1.2, color=line.get_color())
        axes[1][0].plot(t, s1, lw=1.2, color=line.get_color())
        axes[1][1].plot(t, s2, lw=1.2, color=line.get_color())
        axes[2][0].plot(t, d["kappa1"][keep], lw=1.2, color=line.get_color())
        axes[2][1].plot(t, d["kappa2"][keep], lw=1.2, color=line.get_color())
        note = status_of(path)
        notes.append(f"{label}: {note}" if note else label)
    axes[0][0].set_ylabel("‖σ1‖ [m/s]")
    axes[0][1].set_ylabel("|σ2| [m/s]")
    axes[1][0].set_ylabel("‖s1‖ [m/s]")
    axes[1][1].set_ylabel("|s2| [m/s]")
    axes[2][0].set_ylabel("κ1 [m/s²]")
    axes[2][1].set_ylabel("κ2 [m/s²]")
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("Reaching phase: σ, the law's s and its gains κ (x–y and z)\n" + "; ".join(notes),
                 fontsize=9)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=120)
    plt.close(fig)
    print(f"plot_reaching: wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
