#!/usr/bin/python3
"""Figures of a `wayguide run` results folder, like the paper's Figs. 2-4.

    /usr/bin/python3 tools/plot_run.py results/paper

reads DIR/<guidance>/timeseries.csv for every guidance folder and writes DIR/figures/:
  fig2_<guidance>.png   position and heading, command and reference against time (Fig. 2)
  fig3_<guidance>.png   sliding variables and switching gains (Fig. 3; laws that have them)
  fig4_paths.png        the 3-D path of every law with the waypoints (Fig. 4)
  tracking_error.png    ‖r − η‖ against time for every law
"""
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
    names = [h.split("[")[0] for h in header]
    return {n: data[:, i] for i, n in enumerate(names)}


def waypoints_of(run_dir):
    """Waypoints are where the active index changes; the metrics list how many there are."""
    try:
        with open(os.path.join(run_dir, "metrics.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def fig2(name, d, out):
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    labels = [("r_x", "cmd_x", "eta_x", "x [m]"), ("r_y", "cmd_y", "eta_y", "y [m]"),
              ("r_z", "cmd_z", "eta_z", "z [m]"), ("alpha3", "cmd_psi", "eta_psi", "ψ [rad]")]
    t = d["t"]
    for ax, (actual, cmd, ref, label) in zip(axes, labels):
        ax.plot(t, d[cmd], color="tab:orange", lw=0.6, alpha=0.8, label="command (r̄, ψ̄)")
        ax.plot(t, d[ref], color="k", lw=1.0, ls="--", label="reference η")
        ax.plot(t, d[actual], color="tab:blue", lw=1.4, label="vehicle")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), fontsize=8, ncol=3, frameon=False)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{name}: position and heading, commands and reference (cf. paper Fig. 2)", y=0.995)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def fig3(name, d, out):
    if np.all(np.isnan(d["s2"])):
        return False
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    t = d["t"]
    for key, label in [("s1_x", "s1,x"), ("s1_y", "s1,y"), ("s2", "s2"), ("s3", "s3")]:
        axes[0].plot(t, d[key], lw=0.8, label=label)
    axes[0].set_ylabel("sliding variables")
    axes[0].legend(fontsize=8, ncol=4)
    axes[0].grid(alpha=0.3)
    # κ of the AGSMC family, or the super-twisting's α (its own columns: other units).
    gains = [("kappa1", "κ1"), ("kappa2", "κ2"), ("kappa3", "κ3")]
    ylabel = "switching gains κ"
    if np.all(np.isnan(d["kappa1"])) and "alpha_xy" in d and not np.all(np.isnan(d["alpha_xy"])):
        gains = [("alpha_xy", "α (x–y)"), ("alpha_z", "α (z)"), ("alpha_psi", "α (ψ)")]
        ylabel = "super-twisting gains α"
    for key, label in gains:
        axes[1].plot(t, d[key], lw=1.4, label=label)
    axes[1].set_ylabel(ylabel)
    axes[1].set_xlabel("t [s]")
    axes[1].legend(fontsize=8)
    axes[1].grid(alpha=0.3)
    fig.suptitle(f"{name}: sliding variables and switching gains (cf. paper Fig. 3)")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return True


def waypoint_positions(d):
    """The waypoint list is not in the CSV; the reference converges to it. Use the reference at
    the end of each active-waypoint interval as the marker position (exact once it settles)."""
    w = d["waypoint"]
    idx = [i for i in range(1, len(w)) if w[i] != w[i - 1]] + [len(w) - 1]
    return np.array([[d["eta_x"][i], d["eta_y"][i], d["eta_z"][i]] for i in idx])


def fig4(runs, out, waypoints=None):
    fig = plt.figure(figsize=(12, 5.5))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2)
    first = next(iter(runs.values()))
    ax3.plot(first["eta_x"], first["eta_y"], first["eta_z"], "k--", lw=1.0, label="reference η")
    ax2.plot(first["eta_x"], first["eta_y"], "k--", lw=1.0, label="reference η")
    for name, d in runs.items():
        ax3.plot(d["r_x"], d["r_y"], d["r_z"], lw=1.4, label=name)
        ax2.plot(d["r_x"], d["r_y"], lw=1.4, label=name)
    if waypoints is not None and len(waypoints):
        ax3.scatter(waypoints[:, 0], waypoints[:, 1], waypoints[:, 2], color="red", s=30, label="waypoints")
        ax2.scatter(waypoints[:, 0], waypoints[:, 1], color="red", s=30, zorder=5)
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    # One legend for both panels, below them, so that it hides no path.
    handles, labels = ax3.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 5), fontsize=8, frameon=False)
    ax2.set_xlabel("x [m]")
    ax2.set_ylabel("y [m]")
    ax2.set_aspect("equal", adjustable="datalim")
    ax2.grid(alpha=0.3)
    ax2.set_title("top view")
    fig.suptitle("paths of every guidance law (cf. paper Fig. 4)")
    rows = (len(labels) + 4) // 5
    fig.tight_layout(rect=(0, 0.035 * rows + 0.02, 1, 1))
    fig.savefig(out, dpi=130)
    plt.close(fig)


def tracking_error(runs, out):
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for name, d in runs.items():
        e = np.sqrt((d["r_x"] - d["eta_x"]) ** 2 + (d["r_y"] - d["eta_y"]) ** 2 + (d["r_z"] - d["eta_z"]) ** 2)
        ax.plot(d["t"], e, lw=1.0, label=name)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("‖r − η‖ [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        print(__doc__)
        return 2
    root = argv[1]
    runs = {}
    for name in sorted(os.listdir(root)):
        path = os.path.join(root, name, "timeseries.csv")
        if os.path.isfile(path):
            runs[name] = load(path)
    if not runs:
        print(f"plot_run.py: no <guidance>/timeseries.csv under {root}", file=sys.stderr)
        return 1
    figures = os.path.join(root, "figures")
    os.makedirs(figures, exist_ok=True)
    written = []
    for name, d in runs.items():
        fig2(name, d, os.path.join(figures, f"fig2_{name}.png"))
        written.append(f"fig2_{name}.png")
        if fig3(name, d, os.path.join(figures, f"fig3_{name}.png")):
            written.append(f"fig3_{name}.png")
    wp_file = os.path.join(root, "waypoints.csv")
    if os.path.isfile(wp_file):
        waypoints = np.atleast_2d(np.genfromtxt(wp_file, delimiter=",", skip_header=1))[:, :3]
    else:  # an older folder: the reference at each switch marks the waypoint
        waypoints = waypoint_positions(max(runs.values(), key=lambda d: np.nanmax(d["waypoint"])))
    fig4(runs, os.path.join(figures, "fig4_paths.png"), waypoints)
    tracking_error(runs, os.path.join(figures, "tracking_error.png"))
    written += ["fig4_paths.png", "tracking_error.png"]
    print(f"plot_run.py: wrote {len(written)} figures to {figures}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
