#!/usr/bin/python3
"""Where each guidance law flies: success and error maps from envelope campaigns.

    tools/plot_envelope.py DIR [DIR ...] --out OUT [--formats png,pdf]

Reads each DIR/runs.csv (`wayguide campaign experiments/envelope/campaign.yaml`, and
`.../missions.yaml`) and writes into OUT
  envelope.md            a table: per law, the share of runs that complete on each axis, and how
                         many of the axes' cells it flies (>= 90 % of their runs complete)
  envelope.csv           one row per (scenario, axis, value, law): runs, completed, success, the
                         median RMS error of the completed runs
  success_<map>.*        one panel per law on shared axes, each cell the share of its runs that
                         complete; error_<map>.* the same with the completed runs' median RMS error
A map is a group of settings: the initial velocity's six directions × its speed, the start's
roll and roll rate, the disturbance's axes (size, frequency, step, random walk, Dryden wind), and
each mission scenario's maximum acceleration × jerk. A setting `NAME=VALUE` (a sweep) is the
cell (row NAME, column VALUE) of its map.
"""
import argparse
import csv
import math
import os
import statistics
import sys

import wayguide_style as style

# The maps: title, the rows (setting names, in order), the row and column labels. A setting
# whose name no map lists goes to the "other" map.
MAPS = [
    ("velocity", "initial velocity", ["v_east", "v_north", "v_west", "v_south", "v_up", "v_down"],
     "direction", "speed (m/s)"),
    ("start", "initial attitude and rate", ["roll", "roll_rate"], "",
     "roll (rad) / roll rate (rad/s)"),
    ("disturbance", "the disturbance's size and kind",
     ["amplitude", "frequency", "step", "random_walk", "dryden"], "",
     "× paper / force ω (rad/s) / step (N) / walk q (N/√s) / W20 (m/s)"),
    ("aggressiveness", "reference aggressiveness", ["acceleration_1", "acceleration_2",
                                                    "acceleration_3"],
     "max acceleration", "max jerk (m/s³)"),
]
ROW_LABELS = {"v_east": "east", "v_north": "north", "v_west": "west", "v_south": "south",
              "v_up": "up", "v_down": "down", "roll": "roll", "roll_rate": "roll rate",
              "amplitude": "size ×", "frequency": "force ω", "step": "step at 12 s",
              "random_walk": "random walk", "dryden": "Dryden W20",
              "acceleration_1": "1 m/s²", "acceleration_2": "2 m/s²", "acceleration_3": "3 m/s²"}
FLIES = 0.9  # a cell the law flies: at least this share of its runs complete


def read_runs(folders):
    rows = []
    for folder in folders:
        path = os.path.join(folder, "runs.csv")
        try:
            with open(path, newline="", encoding="utf-8") as f:
                rows += list(csv.DictReader(f))
        except OSError as e:
            sys.exit(f"plot_envelope: cannot read {path}: {e.strerror}")
    if not rows:
        sys.exit("plot_envelope: no runs in " + ", ".join(folders))
    for key in ("scenario", "setting", "guidance", "status", "rms_tracking_error_m"):
        if key not in rows[0]:
            sys.exit(f"plot_envelope: {folders[0]}/runs.csv has no column '{key}'")
    return rows


def split_setting(name):
    """'v_east=1.5' -> ('v_east', '1.5'); a setting without a sweep is its own row, one cell."""
    if "=" in name:
        row, value = name.split("=", 1)
        return row, value
    return name, ""


def cells_of(rows):
    """{(scenario, row, value, law): [runs]} and the laws in drawing order."""
    cells = {}
    for r in rows:
        row, value = split_setting(r["setting"])
        cells.setdefault((r["scenario"], row, value, r["guidance"]), []).append(r)
    laws = style.sorted_laws({r["guidance"] for r in rows})
    return cells, laws


def summarise(runs):
    done = [r for r in runs if r["status"] in ("completed", "degraded")]
    errors = [float(r["rms_tracking_error_m"]) for r in done if r["rms_tracking_error_m"]]
    return {"runs": len(runs), "completed": len(done), "success": len(done) / len(runs),
            "median_rms_m": statistics.median(errors) if errors else math.nan}


def number_key(v):
    try:
        return (0, float(v))
    except ValueError:
        return (1, v)


def map_layout(cells, scenario, rows):
    """The rows of a map that have runs, and each row's sorted values."""
    layout = []
    for row in rows:
        values = sorted({k[2] for k in cells if k[0] == scenario and k[1] == row}, key=number_key)
        if values:
            layout.append((row, values))
    return layout


def draw(plt, layout, cells, scenario, laws, quantity, title, xlabel, folder, stem, formats):
    import matplotlib.colors as mcolors
    import numpy as np

    width = max(len(values) for _, values in layout)
    # The laws this map has runs of (a mission campaign may fly fewer than the envelope's).
    rows = {row for row, _ in layout}
    laws = [l for l in laws if any(k[0] == scenario and k[1] in rows and k[3] == l for k in cells)]
    n = len(laws)
    columns = min(4, n)
    lines = math.ceil(n / columns)
    height = lines * (0.36 * len(layout) + 0.75) + 0.5
    fig, axes = plt.subplots(lines, columns, figsize=(1.75 * columns + 1.6, max(2.0, height)),
                             squeeze=False, sharex=True, sharey=True, constrained_layout=True)
    if quantity == "success":
        cmap, norm = plt.get_cmap("RdYlGn"), mcolors.Normalize(0.0, 1.0)
    else:
        finite = [summarise(v)["median_rms_m"] for k, v in cells.items() if k[0] == scenario]
        finite = [x for x in finite if math.isfinite(x) and x > 0]
        lo, hi = (min(finite), max(finite)) if finite else (1e-3, 1.0)
        cmap, norm = plt.get_cmap("viridis_r"), mcolors.LogNorm(lo, max(hi, lo * 1.01))
    image = None
    for i, law in enumerate(laws):
        ax = axes[i // columns][i % columns]
        grid = np.full((len(layout), width), np.nan)
        for y, (row, values) in enumerate(layout):
            for x, value in enumerate(values):
                runs = cells.get((scenario, row, value, law))
                if not runs:
                    continue
                s = summarise(runs)
                grid[y, x] = s["success"] if quantity == "success" else s["median_rms_m"]
                text = (f"{s['success'] * 100:.0f}" if quantity == "success" else
                        (style.plain_number(s["median_rms_m"], 2) if math.isfinite(
                            s["median_rms_m"]) else "–"))
                ax.text(x, y, f"{value}\n{text}", ha="center", va="center", fontsize=5)
        image = ax.imshow(np.ma.masked_invalid(grid), cmap=cmap, norm=norm, aspect="auto")
        ax.set_title(law, fontsize=8, color=style.law_style(law)[0])
        ax.set_yticks(range(len(layout)))
        ax.set_yticklabels([ROW_LABELS.get(r, r) for r, _ in layout], fontsize=7)
        ax.set_xticks([])
        ax.grid(False)
    for j in range(n, lines * columns):
        axes[j // columns][j % columns].axis("off")
    fig.supxlabel(xlabel, fontsize=7)
    label = ("share of runs that complete (cell: value, %)" if quantity == "success"
             else "median RMS error of the completed runs, m (cell: value, m)")
    fig.suptitle(f"{title}: {label}", fontsize=8)
    fig.colorbar(image, ax=axes, shrink=0.9, pad=0.01, aspect=30)
    names = style.save(fig, folder, stem, formats)
    plt.close(fig)
    return names


def table(cells, laws, maps_present):
    """Markdown: per law, success per map and the count of cells it flies."""
    head = ["law"] + [f"{title} (% complete)" for _, title, _ in maps_present] + \
           [f"cells flown (≥ {FLIES * 100:.0f} %)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out_rows = []
    for law in laws:
        cols, flown, total = [], 0, 0
        for scenario, _, rows in maps_present:
            runs = [r for k, v in cells.items() if k[3] == law and k[0] == scenario and
                    k[1] in rows for r in v]
            done = sum(r["status"] in ("completed", "degraded") for r in runs)
            cols.append(f"{100 * done / len(runs):.0f}" if runs else "–")
            for k, v in cells.items():
                if k[3] == law and k[0] == scenario and k[1] in rows:
                    total += 1
                    flown += summarise(v)["success"] >= FLIES
        out_rows.append((law, cols, flown, total))
    for law, cols, flown, total in sorted(out_rows, key=lambda r: -r[2]):
        lines.append(f"| `{law}` | " + " | ".join(cols) + f" | {flown} of {total} |")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folders", nargs="+", metavar="DIR")
    ap.add_argument("--out", required=True)
    ap.add_argument("--formats", default=None, help="png,pdf,svg (default $WAYGUIDE_FIGURE_FORMATS,"
                    " else png,pdf)")
    args = ap.parse_args()
    formats = style.figure_formats(args.formats)
    rows = read_runs(args.folders)
    cells, laws = cells_of(rows)
    os.makedirs(args.out, exist_ok=True)

    with open(os.path.join(args.out, "envelope.csv"), "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["scenario", "axis", "value", "guidance", "runs", "completed", "success",
                    "median_rms_tracking_error_m"])
        for (scenario, row, value, law), runs in sorted(cells.items()):
            s = summarise(runs)
            w.writerow([scenario, row, value, law, s["runs"], s["completed"], s["success"],
                        "" if math.isnan(s["median_rms_m"]) else repr(s["median_rms_m"])])

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    style.apply_matplotlib_style(plt)
    scenarios = sorted({k[0] for k in cells}, key=lambda s: (s != "paper", s))
    steps, maps_present = [], []
    known = {r for _, _, names, _, _ in MAPS for r in names}
    for scenario in scenarios:
        for stem, title, names, _, xlabel in MAPS + [
                ("other", "other settings",
                 sorted({k[1] for k in cells if k[0] == scenario} - known), "", "value")]:
            layout = map_layout(cells, scenario, names)
            if not layout:
                continue
            name = stem if len(scenarios) == 1 or scenario == "paper" else f"{stem}_{scenario}"
            full = title if scenario == "paper" else f"{title}, {scenario}"
            maps_present.append((scenario, full, [r for r, _ in layout]))
            for quantity in ("success", "error"):
                steps.append((f"{quantity}_{name}", lambda q=quantity, l=layout, s=scenario,
                              t=full, x=xlabel, n=name: draw(plt, l, cells, s, laws, q, t, x,
                                                             args.out, f"{q}_{n}", formats)))
    made = style.run_steps("plot_envelope", steps)
    with open(os.path.join(args.out, "envelope.md"), "w", encoding="utf-8") as f:
        f.write(table(cells, laws, maps_present))
    print(f"plot_envelope: {len(rows)} runs, {len(laws)} laws -> {args.out} "
          f"({len(made)} figure files, envelope.md, envelope.csv)")


if __name__ == "__main__":
    main()
