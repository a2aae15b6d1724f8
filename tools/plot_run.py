#!/usr/bin/python3
"""Figures and the interactive report of a `wayguide run` results folder, like the paper's
Figs. 2-4.

    /usr/bin/python3 tools/plot_run.py DIR [--formats png,pdf,svg] [--no-html] [--shown-as NAME]

reads DIR/<guidance>/timeseries.csv for every guidance folder (with DIR/waypoints.csv,
DIR/obstacles.json and DIR/summary.csv where present) and writes
  DIR/figures/fig2_<guidance>.*   position and heading, command and reference against time (Fig. 2)
  DIR/figures/fig3_<guidance>.*   sliding variables and adaptive gains: switching gains κ, or the
                                  super-twisting's α (Fig. 3; laws that have them)
  DIR/figures/fig4_paths.*        3-D and top view of every law's path, the waypoints and the
                                  obstacles (Fig. 4)
  DIR/figures/tracking_error.*    ‖r − η‖ against time for every law
  DIR/report.html                 all of it, interactive, in one file that needs no network
in each of --formats (default $WAYGUIDE_FIGURE_FORMATS, else png,pdf). Every law has the same
colour, line style and marker in every figure (tools/wayguide_style.py). --shown-as names the
folder in the messages (the run writes into a temporary folder renamed to DIR at the end).
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import wayguide_style as style  # noqa: E402
from run_columns import GAIN_COLUMNS, column, defined, gain_kind  # noqa: E402,F401


def load(path):
    """{column name without its unit: numpy array}; an empty cell is NaN. A second header row of
    units (a row that is not numbers) is skipped."""
    import pandas as pd

    with open(path, newline="", encoding="utf-8-sig") as f:
        f.readline()
        second = f.readline().split(",")[0].strip().strip('"')
    skip = [1] if second and not _is_number(second) else None
    frame = pd.read_csv(path, skiprows=skip, encoding="utf-8-sig", na_values=["–"])
    frame = frame.apply(pd.to_numeric, errors="coerce")
    return {str(c).split("[")[0].strip(): frame[c].to_numpy(dtype=float) for c in frame.columns}


def _is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def read_waypoints(root, runs):
    wp_file = os.path.join(root, "waypoints.csv")
    if os.path.isfile(wp_file):
        w = load(wp_file)
        if w and "x" in w:
            return np.column_stack([w["x"], w["y"], w["z"]])
    # An older folder: the reference at the end of each active-waypoint interval marks it.
    d = max(runs.values(), key=lambda d: np.nanmax(column(d, "waypoint")))
    wi = column(d, "waypoint")
    idx = [i for i in range(1, len(wi)) if wi[i] != wi[i - 1]] + [len(wi) - 1]
    return np.array([[d["eta_x"][i], d["eta_y"][i], d["eta_z"][i]] for i in idx])


def read_obstacles(root):
    """DIR/obstacles.json (the scenario's environment), or an empty one."""
    path = os.path.join(root, "obstacles.json")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return {"obstacles": []}


def scenario_name(root, runs):
    """The scenario's name, as the first law's metrics.json gives it, or None."""
    for name in runs:
        try:
            with open(os.path.join(root, name, "metrics.json"), encoding="utf-8") as f:
                return json.load(f).get("scenario")
        except (OSError, ValueError):
            continue
    return None


def read_summary(root):
    path = os.path.join(root, "summary.csv")
    if not os.path.isfile(path):
        return [], []
    with open(path, newline="", encoding="utf-8-sig") as f:
        rows = list(csv.reader(f))
    if not rows:
        return [], []
    header, body = rows[0], rows[1:]
    if body and body[0] and body[0][0].startswith("["):  # a units row
        body = body[1:]
    return header, body


def fig2(name, d, figures, formats):
    colour = style.law_style(name)[0]
    fig, axes = plt.subplots(4, 1, figsize=(7, 8), sharex=True)
    labels = [("r_x", "command_x", "eta_x", "x [m]"), ("r_y", "command_y", "eta_y", "y [m]"),
              ("r_z", "command_z", "eta_z", "z [m]"), ("alpha3", "command_psi", "eta_psi", "ψ [rad]")]
    t = d["t"]
    for ax, (actual, cmd, ref, label) in zip(axes, labels):
        ax.plot(t, d[cmd], color=style.COMMAND, lw=0.7, alpha=0.9, label="command (r̄, ψ̄)")
        ax.plot(t, d[ref], label="reference η", **style.REFERENCE)
        ax.plot(t, d[actual], color=colour, lw=1.4, label=f"vehicle ({name})")
        ax.set_ylabel(label)
    axes[0].legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=3, frameon=False)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{name}: position and heading, commands and reference", y=0.995)
    return style.finish(fig, figures, f"fig2_{name}", formats)


def fig3(name, d, figures, formats):
    kind = gain_kind(d)
    fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    t = d["t"]
    for key, label, ls in [("s1_x", "s1,x", "-"), ("s1_y", "s1,y", "--"), ("s2", "s2", "-."),
                           ("s3", "s3", ":")]:
        axes[0].plot(t, d[key], lw=0.9, ls=ls, label=label)
    axes[0].set_ylabel("sliding variables")
    axes[0].legend(ncol=4)
    symbol = style.GAIN_SYMBOL[kind]
    for (key, label, unit), ls in zip(GAIN_COLUMNS[kind], ["-", "--", "-."]):
        axes[1].plot(t, d[key], lw=1.4, ls=ls, label=f"{label} [{unit}]")
    axes[1].set_ylabel("switching gains κ" if kind == "kappa" else "super-twisting gains α")
    axes[1].set_xlabel("t [s]")
    axes[1].legend()
    fig.suptitle(f"{name}: sliding variables and adaptive gains {symbol}")
    return style.finish(fig, figures, f"fig3_{name}", formats)


def own_signals(folder):
    """[(column, unit)] of the signals a law declares beyond the file's fixed columns: those after
    `alpha_psi` and the measured ones (docs/files.md), with the units of timeseries.units.json."""
    path = os.path.join(folder, "timeseries.units.json")
    if not os.path.isfile(path):
        return []
    with open(path, encoding="utf-8") as f:
        units = json.load(f)
    names = list(units)
    if "alpha_psi" not in names:
        return []
    after = names[names.index("alpha_psi") + 1:]
    return [(c, units[c]) for c in after if not c.startswith("measured_")]


def fig_signals(name, d, signals, figures, formats):
    colour = style.law_style(name)[0]
    fig, axes = plt.subplots(len(signals), 1, figsize=(7, 1.2 + 1.8 * len(signals)), sharex=True,
                             squeeze=False)
    for ax, (key, unit) in zip(axes[:, 0], signals):
        ax.plot(d["t"], column(d, key), color=colour, lw=1.1)
        ax.set_ylabel(f"{key} [{unit}]")
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"{name}: the signals it logs")
    return style.finish(fig, figures, f"signals_{name}", formats)


def draw_obstacles_2d(ax, env):
    from matplotlib.patches import Circle, Rectangle

    for o in env.get("obstacles", []):
        colour = style.OBSTACLE_COLOURS.get(o["type"], "0.5")
        if o["type"] == "box":
            (x0, y0, _), (x1, y1, _) = o["min"], o["max"]
            ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color=colour, alpha=0.55, lw=0))
        else:
            ax.add_patch(Circle(o["center"][:2], o["radius"], color=colour, alpha=0.55, lw=0))


def draw_obstacles_3d(ax, env):
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    for o in env.get("obstacles", []):
        colour = style.OBSTACLE_COLOURS.get(o["type"], "0.5")
        if o["type"] == "box":
            (x0, y0, z0), (x1, y1, z1) = o["min"], o["max"]
            c = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
                 (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
            faces = [(0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (1, 2, 6, 5), (0, 3, 7, 4)]
            ax.add_collection3d(Poly3DCollection([[c[i] for i in f] for f in faces], facecolor=colour,
                                                 edgecolor="0.35", alpha=0.25, lw=0.3))
        elif o["type"] == "cylinder":
            a, z = np.meshgrid(np.linspace(0, 2 * np.pi, 20), [o["z_min"], o["z_max"]])
            ax.plot_surface(o["center"][0] + o["radius"] * np.cos(a),
                            o["center"][1] + o["radius"] * np.sin(a), z, color=colour, alpha=0.3,
                            lw=0)
        else:
            u, v = np.mgrid[0:2 * np.pi:16j, 0:np.pi:8j]
            c, r = o["center"], o["radius"]
            ax.plot_surface(c[0] + r * np.cos(u) * np.sin(v), c[1] + r * np.sin(u) * np.sin(v),
                            c[2] + r * np.cos(v), color=colour, alpha=0.3, lw=0)


def fig4(runs, waypoints, env, figures, formats):
    fig = plt.figure(figsize=(11, 5.2))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2)
    draw_obstacles_3d(ax3, env)
    draw_obstacles_2d(ax2, env)
    first = next(iter(runs.values()))
    ax3.plot(first["eta_x"], first["eta_y"], first["eta_z"], label="reference η", **style.REFERENCE)
    ax2.plot(first["eta_x"], first["eta_y"], **style.REFERENCE)
    for name in style.sorted_laws(runs):
        d = runs[name]
        kw = style.line_kwargs(name, len(d["t"]))
        ax3.plot(d["r_x"], d["r_y"], d["r_z"], **kw)
        ax2.plot(d["r_x"], d["r_y"], **kw)
    if waypoints is not None and len(waypoints):
        marker = dict(style.WAYPOINT)
        if len(waypoints) > 12:  # a planned mission: many, close together; the paths stay visible
            marker.update(s=28, linewidths=0.4)
        ax3.scatter(waypoints[:, 0], waypoints[:, 1], waypoints[:, 2], label="waypoints",
                    depthshade=False, zorder=10, **marker)
        ax2.scatter(waypoints[:, 0], waypoints[:, 1], zorder=10, **marker)
    if env.get("obstacles"):
        from matplotlib.patches import Patch

        kinds = sorted({o["type"] for o in env["obstacles"]})
        proxies = [Patch(color=style.OBSTACLE_COLOURS.get(k, "0.5"), alpha=0.55,
                         label=f"obstacle ({k})") for k in kinds]
    else:
        proxies = []
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    handles, labels = ax3.get_legend_handles_labels()
    handles += proxies
    labels += [p.get_label() for p in proxies]
    ncol = min(len(labels), 6)
    fig.legend(handles, labels, loc="lower center", ncol=ncol, frameon=False)
    ax2.set_xlabel("x [m]")
    ax2.set_ylabel("y [m]")
    ax2.set_aspect("equal", adjustable="datalim")
    ax2.set_title("top view")
    fig.suptitle("paths of every guidance law")
    rows = (len(labels) + ncol - 1) // ncol
    return style.finish(fig, figures, "fig4_paths", formats, rect=(0, 0.045 * rows + 0.01, 1, 1))


def tracking_error(runs, figures, formats):
    fig, ax = plt.subplots(figsize=(7, 3.2))
    for name in style.sorted_laws(runs):
        d = runs[name]
        e = np.sqrt((d["r_x"] - d["eta_x"]) ** 2 + (d["r_y"] - d["eta_y"]) ** 2 +
                    (d["r_z"] - d["eta_z"]) ** 2)
        ax.plot(d["t"], e, **style.line_kwargs(name, len(e), lw=1.0))
    ax.set_xlabel("t [s]")
    ax.set_ylabel("‖r − η‖ [m]")
    ax.legend(ncol=2)
    return style.finish(fig, figures, "tracking_error", formats)


def main(argv):
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    ap.add_argument("folder", help="a `wayguide run` results folder")
    ap.add_argument("--formats", help="figure formats, comma-separated: png, pdf, svg")
    ap.add_argument("--no-html", action="store_true", help="no report.html")
    ap.add_argument("--no-figures", action="store_true", help="only report.html")
    ap.add_argument("--shown-as", help="the folder's name in messages (default: FOLDER)")
    ap.add_argument("-q", "--quiet", action="store_true", help="no progress lines (errors still)")
    args = ap.parse_args(argv[1:])
    root = args.folder
    shown = args.shown_as or root
    try:
        formats = style.figure_formats(args.formats)
    except ValueError as e:
        print(f"plot_run.py: {e}", file=sys.stderr)
        return 2
    style.apply_matplotlib_style(plt)
    runs = {}
    for name in sorted(os.listdir(root)):
        path = os.path.join(root, name, "timeseries.csv")
        if os.path.isfile(path):
            runs[name] = load(path)
    if not runs:
        print(f"plot_run.py: no <guidance>/timeseries.csv under {shown}", file=sys.stderr)
        return 1
    waypoints = read_waypoints(root, runs)
    env = read_obstacles(root)
    figures = os.path.join(root, "figures")
    os.makedirs(figures, exist_ok=True)
    steps = []
    if not args.no_figures:
        for name, d in runs.items():
            steps.append((f"fig2_{name}", lambda n=name, d=d: fig2(n, d, figures, formats)))
            if gain_kind(d) and defined(column(d, "s2")):
                steps.append((f"fig3_{name}", lambda n=name, d=d: fig3(n, d, figures, formats)))
            signals = own_signals(os.path.join(root, name))
            if signals:
                steps.append((f"signals_{name}", lambda n=name, d=d, s=signals:
                              fig_signals(n, d, s, figures, formats)))
        steps.append(("fig4_paths", lambda: fig4(runs, waypoints, env, figures, formats)))
        steps.append(("tracking_error", lambda: tracking_error(runs, figures, formats)))
    if not args.no_html:
        def html():
            import report_html

            header, rows = read_summary(root)
            folder = os.path.basename(os.path.normpath(shown))
            scenario = scenario_name(root, runs)
            title = f"{scenario} ({folder})" if scenario and scenario != folder else folder
            report_html.write_run_report(os.path.join(root, "report.html"), runs, waypoints, env,
                                         header, rows, title=title)
            return ["report.html"]
        steps.append(("report.html", html))
    written = style.run_steps("plot_run.py", steps, quiet=args.quiet)
    n_fig = sum(1 for w in written if w != "report.html")
    parts = []
    if n_fig:
        parts.append(f"{n_fig} figure files ({', '.join(formats)}) to {os.path.join(shown, 'figures')}")
    if "report.html" in written:
        parts.append(os.path.join(shown, "report.html"))
    if not args.quiet:
        print(f"plot_run.py: wrote {' and '.join(parts) or 'nothing'}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
