#!/usr/bin/python3
"""Tables and figures from a campaign folder (the output of `wayguide campaign`).

    tools/campaign_report.py DIR [--out DIR/report] [--no-figures]

Reads DIR/runs.csv and writes, per (scenario, setting) group and method:
  DIR/report/tables.md    Markdown (for the docs): success rate, mean ± std and worst case of each
                          metric, and a rank
  DIR/report/tables.tex   the same as LaTeX booktabs tables (for a paper)
  DIR/report/summary.csv  the same numbers, one row per (scenario, setting, method), full precision
  DIR/report/box_<metric>.png, sweep_<parameter>.png, trajectories_<setting>.png  (matplotlib)

Success is the share of runs whose status is `completed`; `degraded` runs (the guidance's solver
fell back on most steps) are counted in the success cell and in summary.csv's degraded_runs.
The rank orders the methods of a group by success rate (higher first), then by the mean of
the ranking metric (lower first; default rms_tracking_error_m). Means and standard deviations
(sample, n − 1) are over the runs where the metric is defined; "worst" is the largest value.
"""
import argparse
import csv
import math
import os
import sys
from collections import OrderedDict

# (column, label, unit) of the metrics the tables show, lower is better for all.
METRICS = [
    ("rms_tracking_error_m", "RMS error", "m"),
    ("rms_tracking_error_after_first_waypoint_m", "RMS error after wp 1", "m"),
    ("max_tracking_error_m", "max error", "m"),
    ("rms_heading_error_rad", "RMS heading error", "rad"),
    ("completion_time_s", "completion time", "s"),
    ("max_tilt_rad", "max tilt", "rad"),
    ("command_tv_x_m", "TV of x command", "m"),
    ("command_tv_y_m", "TV of y command", "m"),
    ("command_tv_z_m", "TV of z command", "m"),
    ("command_tv_heading_rad", "TV of heading command", "rad"),
]
BOX_METRICS = ["rms_tracking_error_m", "max_tracking_error_m", "command_tv_z_m"]


def read_runs(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(text):
    if text is None or text == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        return math.nan


def mean_std_worst(values):
    v = [x for x in values if math.isfinite(x)]
    if not v:
        return math.nan, math.nan, math.nan, 0
    m = sum(v) / len(v)
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
    if max(v) == min(v):  # identical runs: no spread, not the round-off of the mean
        m, s = v[0], 0.0
    return m, s, max(v), len(v)


def aggregate(runs, rank_metric="rms_tracking_error_m"):
    """One entry per (scenario, setting, method), in the campaign's order, with a rank."""
    groups = OrderedDict()
    for r in runs:
        key = (r["scenario"], r["setting"])
        groups.setdefault(key, OrderedDict()).setdefault(r["method"], []).append(r)
    out = []
    for (scenario, setting), methods in groups.items():
        rows = []
        for method, rs in methods.items():
            row = OrderedDict(scenario=scenario, setting=setting, parameter=rs[0]["parameter"],
                              value=rs[0]["value"], method=method, runs=len(rs))
            row["success_rate"] = sum(1 for r in rs if r["status"] == "completed") / len(rs)
            # Flown to the end, but mostly by the solver's fallback: not a success, and said so.
            row["degraded_runs"] = sum(1 for r in rs if r["status"] == "degraded")
            # The adaptive gain (κ, or super-twisting's α) and how many runs end with one at its
            # ceiling: a gain held at its cap wanted more than it was allowed.
            gains = [r.get("adaptive_gain", "") for r in rs if r.get("adaptive_gain", "")]
            row["adaptive_gain"] = gains[0] if gains else ""
            row["runs_gain_at_cap"] = sum(1 for r in rs if number(r.get("gains_at_cap", "")) > 0)
            for col, _, _ in METRICS:
                m, s, w, n = mean_std_worst([number(r[col]) for r in rs])
                row[col + "_mean"], row[col + "_std"], row[col + "_worst"], row[col + "_n"] = m, s, w, n
            rows.append(row)
        def key_of(row):
            m = row[rank_metric + "_mean"]
            return (-row["success_rate"], m if math.isfinite(m) else math.inf)
        for rank, row in enumerate(sorted(rows, key=key_of), start=1):
            row["rank"] = rank
        out.extend(rows)
    return out


def fmt(x, digits=3):
    if not math.isfinite(x):
        return "–"
    if x != 0 and (abs(x) < 1e-3 or abs(x) >= 1e4):
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}" if abs(x) >= 1 else f"{x:.{digits}f}".rstrip("0").rstrip(".") if x else "0"


def cell(row, col):
    m, s, w = row[col + "_mean"], row[col + "_std"], row[col + "_worst"]
    if not math.isfinite(m):
        return "–"
    return f"{fmt(m)} ± {fmt(s)} ({fmt(w)})"


GAIN_SYMBOL = {"kappa": "κ", "alpha": "α"}


def gain_cell(row):
    """Runs whose adaptive gain ends at its ceiling, e.g. "50/50 (α)"; "–" without a gain."""
    if not row["adaptive_gain"]:
        return "–"
    symbol = GAIN_SYMBOL.get(row["adaptive_gain"], row["adaptive_gain"])
    return f"{row['runs_gain_at_cap']}/{row['runs']} ({symbol})"


def markdown(summary, title=None):
    lines = []
    if title:
        lines += [f"## {title}", ""]
    lines.append("Each cell: mean ± standard deviation (worst) over the runs where the metric is "
                 "defined. Success: status completed (every waypoint reached, without "
                 "divergence, collision, or a guidance that fell back on most steps: degraded). TV: "
                 "total variation Σ|Δu| of each command (chattering). Gain at cap: runs whose "
                 "adaptive gain (κ, or super-twisting's α) ends at its ceiling.")
    lines.append("")
    group = None
    for row in summary:
        g = (row["scenario"], row["setting"])
        if g != group:
            group = g
            lines += ["", f"### {row['scenario']} — {row['setting']}", ""]
            header = ["rank", "method", "runs", "success"] + [f"{label} [{unit}]" for _, label, unit in METRICS]
            header.append("gain at cap")
            lines.append("| " + " | ".join(header) + " |")
            lines.append("|" + "|".join(["---:", ":---", "---:", "---:"] + ["---:"] * (len(METRICS) + 1)) + "|")
        success = f"{100 * row['success_rate']:.0f} %"
        if row["degraded_runs"]:
            success += f" ({row['degraded_runs']} degraded)"
        cells = [str(row["rank"]), f"`{row['method']}`", str(row["runs"]), success]
        cells += [cell(row, col) for col, _, _ in METRICS]
        cells.append(gain_cell(row))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def latex_escape(text):
    return str(text).replace("\\", "\\textbackslash{}").replace("_", "\\_").replace("%", "\\%").replace("&", "\\&").replace("#", "\\#")


def latex(summary):
    out = ["% Generated by tools/campaign_report.py; needs \\usepackage{booktabs}", ""]
    group = None
    cols = "rlrr" + "r" * (len(METRICS) + 1)
    def close():
        out.extend(["\\bottomrule", "\\end{tabular}", "\\end{table}", ""])
    for row in summary:
        g = (row["scenario"], row["setting"])
        if g != group:
            if group is not None:
                close()
            group = g
            out += ["\\begin{table}", "\\centering",
                    f"\\caption{{{latex_escape(row['scenario'])}, {latex_escape(row['setting'])}: mean $\\pm$ std (worst)}}",
                    f"\\begin{{tabular}}{{{cols}}}", "\\toprule",
                    " & ".join(["Rank", "Method", "Runs", "Success"] +
                               [f"{latex_escape(label)} [{unit}]" for _, label, unit in METRICS] +
                               ["Gain at cap"]) + " \\\\",
                    "\\midrule"]
        cells = [str(row["rank"]), f"\\texttt{{{latex_escape(row['method'])}}}", str(row["runs"]),
                 f"{100 * row['success_rate']:.0f}\\,\\%"]
        cells += [latex_escape(cell(row, col)).replace("±", "$\\pm$").replace("–", "--") for col, _, _ in METRICS]
        cells.append(latex_escape(gain_cell(row)).replace("κ", "$\\kappa$").replace("α", "$\\alpha$").replace("–", "--"))
        out.append(" & ".join(cells) + " \\\\")
    if group is not None:
        close()
    return "\n".join(out)


def write_summary_csv(summary, path):
    if not summary:
        open(path, "w").close()
        return
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        keys = list(summary[0].keys())
        w.writerow(keys)
        for row in summary:
            w.writerow(["" if isinstance(row[k], float) and not math.isfinite(row[k]) else
                        repr(row[k]) if isinstance(row[k], float) else row[k] for k in keys])


def figures(runs, summary, folder, out):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("campaign_report: matplotlib missing, no figures", file=sys.stderr)
        return []
    made = []
    methods = list(OrderedDict.fromkeys(r["method"] for r in runs))
    settings = list(OrderedDict.fromkeys(r["setting"] for r in runs))
    non_sweep = [s for s in settings if not any(r["parameter"] for r in runs if r["setting"] == s)]
    # Box plots of the main metrics, one panel per non-swept setting (a sweep gets its own plot).
    for metric in BOX_METRICS:
        shown = non_sweep if non_sweep else settings[:1]
        if not shown:
            continue
        fig, axes = plt.subplots(1, len(shown), figsize=(max(5, 3.2 * len(shown)), 3.6), squeeze=False)
        for ax, setting in zip(axes[0], shown):
            data = [[number(r[metric]) for r in runs if r["setting"] == setting and r["method"] == m] for m in methods]
            data = [[x for x in d if math.isfinite(x)] or [math.nan] for d in data]
            ax.boxplot(data, labels=methods, showfliers=True)
            ax.set_title(setting, fontsize=9)
            ax.tick_params(axis="x", rotation=60, labelsize=7)
            ax.set_yscale("log") if all(x > 0 for d in data for x in d if math.isfinite(x)) else None
            ax.grid(alpha=0.3)
        axes[0][0].set_ylabel(metric)
        fig.tight_layout()
        name = f"box_{metric}.png"
        fig.savefig(os.path.join(out, name), dpi=110)
        plt.close(fig)
        made.append(name)
    # Sweeps: the ranking metric and the success rate against the swept value.
    params = OrderedDict.fromkeys(r["parameter"] for r in runs if r["parameter"])
    for p in params:
        rows = [s for s in summary if s["parameter"] == p]
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.4))
        for m in methods:
            pts = sorted((number(s["value"]), s["rms_tracking_error_m_mean"], s["success_rate"]) for s in rows if s["method"] == m)
            if not pts:
                continue
            a1.plot([x for x, _, _ in pts], [y for _, y, _ in pts], marker="o", label=m)
            a2.plot([x for x, _, _ in pts], [100 * z for _, _, z in pts], marker="o", label=m)
        a1.set_xlabel(p); a1.set_ylabel("mean RMS error [m]"); a1.set_yscale("log"); a1.grid(alpha=0.3)
        a2.set_xlabel(p); a2.set_ylabel("success [%]"); a2.set_ylim(-5, 105); a2.grid(alpha=0.3)
        if all(number(s["value"]) > 0 for s in rows):
            a1.set_xscale("log"); a2.set_xscale("log")
        a1.legend(fontsize=7)
        fig.tight_layout()
        name = f"sweep_{p}.png"
        fig.savefig(os.path.join(out, name), dpi=110)
        plt.close(fig)
        made.append(name)
    # Overlaid trajectories of one seed, per setting that recorded them.
    tdir = os.path.join(folder, "trajectories")
    if os.path.isdir(tdir):
        by_setting = OrderedDict()
        for f in sorted(os.listdir(tdir)):
            if f.endswith(".csv") and f.count("__") == 3:
                scenario, setting, method, seed = f[:-4].split("__")
                by_setting.setdefault((scenario, setting, seed), []).append((method, os.path.join(tdir, f)))
        for (scenario, setting, seed), files in by_setting.items():
            fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
            ref_drawn = False
            order = {m: i for i, m in enumerate(methods)}
            for method, path in sorted(files, key=lambda x: order.get(x[0], 99)):
                with open(path, newline="") as fh:
                    rows = list(csv.DictReader(fh))
                t = [float(r["t[s]"]) for r in rows]
                x = [float(r["r_x[m]"]) for r in rows]
                y = [float(r["r_y[m]"]) for r in rows]
                z = [float(r["r_z[m]"]) for r in rows]
                if not ref_drawn:
                    a1.plot([float(r["eta_x[m]"]) for r in rows], [float(r["eta_y[m]"]) for r in rows], "k--", lw=1, label="reference η")
                    a2.plot(t, [float(r["eta_z[m]"]) for r in rows], "k--", lw=1, label="reference η")
                    ref_drawn = True
                a1.plot(x, y, lw=1, label=method)
                a2.plot(t, z, lw=1, label=method)
            a1.set_xlabel("x [m]"); a1.set_ylabel("y [m]"); a1.axis("equal"); a1.grid(alpha=0.3)
            a2.set_xlabel("t [s]"); a2.set_ylabel("z [m]"); a2.grid(alpha=0.3)
            a1.legend(fontsize=7)
            fig.suptitle(f"{scenario}, {setting}, {seed}", fontsize=9)
            fig.tight_layout()
            name = f"trajectories_{setting.replace('=', '_')}.png"
            fig.savefig(os.path.join(out, name), dpi=110)
            plt.close(fig)
            made.append(name)
    return made


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder", help="campaign output folder (holds runs.csv)")
    ap.add_argument("--out", help="where to write (default FOLDER/report)")
    ap.add_argument("--rank-by", default="rms_tracking_error_m", help="metric that ranks methods")
    ap.add_argument("--title", help="heading of the Markdown tables")
    ap.add_argument("--no-figures", action="store_true")
    args = ap.parse_args(argv)
    runs_path = os.path.join(args.folder, "runs.csv")
    if not os.path.exists(runs_path):
        print(f"campaign_report: {runs_path} does not exist (run `wayguide campaign` first)", file=sys.stderr)
        return 2
    runs = read_runs(runs_path)
    if not runs:
        print(f"campaign_report: {runs_path} has no runs", file=sys.stderr)
        return 2
    if args.rank_by not in runs[0]:
        print(f"campaign_report: --rank-by {args.rank_by} is not a column of runs.csv", file=sys.stderr)
        return 2
    out = args.out or os.path.join(args.folder, "report")
    os.makedirs(out, exist_ok=True)
    summary = aggregate(runs, args.rank_by)
    with open(os.path.join(out, "tables.md"), "w") as f:
        f.write(markdown(summary, args.title))
    with open(os.path.join(out, "tables.tex"), "w") as f:
        f.write(latex(summary))
    write_summary_csv(summary, os.path.join(out, "summary.csv"))
    made = [] if args.no_figures else figures(runs, summary, args.folder, out)
    print(f"campaign_report: {len(runs)} runs, {len(summary)} rows -> {out} ({len(made)} figures)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
