#!/usr/bin/python3
"""Tables and figures from a campaign folder (the output of `wayguide campaign`).

    tools/campaign_report.py DIR [--out DIR/report] [--no-figures] [--no-html] [--formats png,pdf]

Reads DIR/runs.csv (and DIR/trajectories/) and writes, per (scenario, setting) group and method:
  DIR/report/tables.md    Markdown (for the docs): success rate, mean ± std and worst case of each
                          metric, the methods in rank order
  DIR/report/tables.tex   the same as LaTeX booktabs tables (for a paper)
  DIR/report/summary.csv  the same numbers, one row per (scenario, setting, method), full precision
  DIR/report/box_<metric>.*, sweep_<parameter>.*, trajectories_<setting>.*  (matplotlib, in each of
                          --formats: default $WAYGUIDE_FIGURE_FORMATS, else png,pdf)
  DIR/report.html         all of it, interactive, in one file that needs no network

The tables' numbers have no exponent: each column of a table shows its smallest non-zero mean
with three significant digits, and its standard deviations and worst cases with the same decimal
places; "± std" is left out where the runs agree (one run, or identical values). Every method has
the colour, line style and marker it has in every other figure (tools/wayguide_style.py).

Success is the share of runs whose status is `completed`; `degraded` runs (the guidance's solver
fell back on most steps) are counted in the success cell and in summary.csv's degraded_runs.
The rank orders the methods of a group by success rate (higher first), then by the mean of
the ranking metric (lower first; default rms_tracking_error_m). Means and standard deviations
(sample, n − 1) are over the runs where the metric is defined; "worst" is the largest value.
"""
import argparse
import csv
import json
import math
import os
import shutil
import sys
from collections import OrderedDict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import campaign_stats as stats  # noqa: E402
from campaign_stats import number, ranked  # noqa: E402,F401
import wayguide_style as style  # noqa: E402

# (column, label, unit) of the metrics the tables show, lower is better for all.
METRICS = [
    ("rms_tracking_error_m", "RMS error", "m"),
    ("rms_tracking_error_after_first_waypoint_m", "RMS error after wp 1", "m"),
    ("max_tracking_error_m", "max error", "m"),
    ("rms_heading_error_rad", "RMS heading error", "rad"),
    ("completion_time_s", "completion time", "s"),
    ("max_tilt_rad", "max tilt", "rad"),
    ("command_total_variation_x", "TV of x command", "m"),
    ("command_total_variation_y", "TV of y command", "m"),
    ("command_total_variation_z", "TV of z command", "m"),
    ("command_total_variation_psi", "TV of heading command", "rad"),
]
TEXT_COLUMNS = {"scenario", "setting", "parameter", "value", "guidance", "adaptive_gain"}
BOX_METRICS = ["rms_tracking_error_m", "max_tracking_error_m", "command_total_variation_z"]


def read_runs(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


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
        groups.setdefault(key, OrderedDict()).setdefault(r["guidance"], []).append(r)
    out = []
    for (scenario, setting), methods in groups.items():
        rows = []
        for method, rs in methods.items():
            row = OrderedDict(scenario=scenario, setting=setting, parameter=rs[0]["parameter"],
                              value=rs[0]["value"], guidance=method, runs=len(rs))
            row["success_rate"] = sum(1 for r in rs if r["status"] == "completed") / len(rs)
            # Flown to the end, but mostly by the solver's fallback: not a success, and said so.
            row["degraded_runs"] = sum(1 for r in rs if r["status"] == "degraded")
            # The adaptive gain (κ, or super-twisting's α) and how many runs end with one at its
            # ceiling: a gain held at its cap wanted more than it was allowed.
            gains = [r.get("adaptive_gain", "") for r in rs if r.get("adaptive_gain", "")]
            row["adaptive_gain"] = gains[0] if gains else ""
            row["runs_gain_at_cap"] = sum(1 for r in rs if number(r.get("adaptive_gains_at_cap", "")) > 0)
            for col, _, _ in METRICS:
                m, s, w, n = mean_std_worst([number(r[col]) for r in rs])
                row[col + "_mean"], row[col + "_std"], row[col + "_worst"], row[col + "_n"] = m, s, w, n
            # The ranking metric's mean with its 95 % bootstrap interval (campaign_stats.py).
            lo, hi = stats.bootstrap_ci([number(r[rank_metric]) for r in rs],
                                        f"{scenario}|{setting}|{method}|{rank_metric}")
            row[rank_metric + "_ci_low"], row[rank_metric + "_ci_high"] = lo, hi
            rows.append(row)
        def key_of(row):
            m = row[rank_metric + "_mean"]
            return (-row["success_rate"], m if math.isfinite(m) else math.inf)
        for rank, row in enumerate(sorted(rows, key=key_of), start=1):
            row["rank"] = rank
        out.extend(rows)
    return out


def column_decimals(summary):
    """{(scenario, setting, column): decimal places}: one per column of each table."""
    values = OrderedDict()
    for row in summary:
        for col, _, _ in METRICS:
            values.setdefault((row["scenario"], row["setting"], col), []).append(row[col + "_mean"])
    return {k: style.decimals_for(v) for k, v in values.items()}


def cell(row, col, decimals):
    """"mean ± std (worst)", with the column's decimal places; no "± std" where the runs agree."""
    m, s, w, n = row[col + "_mean"], row[col + "_std"], row[col + "_worst"], row[col + "_n"]
    if not math.isfinite(m):
        return "–"
    d = decimals[(row["scenario"], row["setting"], col)]
    text = f"{m:.{d}f}"
    if n > 1 and s > 0:
        spread = f"{s:.{d}f}"
        text += f" ± {spread}" if float(spread) != 0 else f" ± <{10.0 ** -d:.{d}f}"
    if n > 1 and w != m:
        text += f" ({w:.{d}f})"
    return text


def gain_cell(row, symbols=style.GAIN_SYMBOL):
    """Runs whose adaptive gain ends at its ceiling, e.g. "50/50 (α)"; "–" without a gain."""
    if not row["adaptive_gain"]:
        return "–"
    symbol = symbols.get(row["adaptive_gain"], row["adaptive_gain"])
    return f"{row['runs_gain_at_cap']}/{row['runs']} ({symbol})"


def success_cell(row):
    text = f"{100 * row['success_rate']:.0f} %"
    if row["degraded_runs"]:
        text += f" ({row['degraded_runs']} degraded)"
    return text


def table_cells(row, decimals):
    """The cells of one summary row, as the Markdown table and report.html show them."""
    return ([str(row["rank"]), row["guidance"], str(row["runs"]), success_cell(row)] +
            [cell(row, col, decimals) for col, _, _ in METRICS] + [gain_cell(row)])


NOTE = ("Each cell: mean ± standard deviation (worst) over the runs where the metric is defined; "
        "no ± (worst) where the runs agree; the ranking metric's 95 % CI is the bootstrap interval "
        "of its mean (2,000 resamples, seeded: the same on every rerun). Methods in rank order: success rate, then the mean of "
        "the ranking metric. Success: status completed (every waypoint reached, without "
        "divergence, collision, or a guidance that fell back on most steps: degraded). TV: "
        "total variation Σ|Δu| of each command (chattering). Gain at cap: runs whose "
        "adaptive gain (κ, or super-twisting's α) ends at its ceiling.")


def ci_metric(summary):
    """The metric whose 95 % interval the rows carry (the ranking metric), or None."""
    if not summary:
        return None
    for key in summary[0]:
        if key.endswith("_ci_low"):
            return key[: -len("_ci_low")]
    return None


def ci_cell(row, metric, decimals):
    lo, hi = row[metric + "_ci_low"], row[metric + "_ci_high"]
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return "–"
    d = decimals.get((row["scenario"], row["setting"], metric), 3)
    return f"[{lo:.{d}f}, {hi:.{d}f}]"


def paired_markdown(runs, summary, reference, metric, decimals):
    """Per group holding `reference` over more than one seed: each other law against it on the
    same seeds (campaign_stats.paired)."""
    label, unit = next(((l, u) for c, l, u in METRICS if c == metric), (metric, ""))
    by_group = OrderedDict()
    for r in runs:
        by_group.setdefault((r["scenario"], r["setting"]), OrderedDict()).setdefault(
            r["guidance"], []).append(r)
    lines = []
    for (scenario, setting), methods in by_group.items():
        ref = methods.get(reference)
        if not ref or len(ref) < 2:
            continue
        d = decimals.get((scenario, setting, metric), 3)
        lines += ["", f"#### {scenario} — {setting}: paired with `{reference}`", "",
                  f"| guidance | seeds | pairs | mean difference in {label} [{unit}] | 95 % CI "
                  f"[{unit}] | signed-rank p | completed (law / `{reference}`) |",
                  "|:---|---:|---:|---:|---:|---:|---:|"]
        for method, rs in methods.items():
            if method == reference:
                continue
            p = stats.paired(ref, rs, metric, number, f"{scenario}|{setting}|{method}|paired")
            mean = f"{p['mean_difference']:+.{d}f}" if math.isfinite(p["mean_difference"]) else "–"
            ci = (f"[{p['ci_low']:+.{d}f}, {p['ci_high']:+.{d}f}]"
                  if math.isfinite(p["ci_low"]) else "–")
            pv = f"{p['p_value']:.2g}" if math.isfinite(p["p_value"]) else "–"
            lines.append(f"| `{method}` | {p['seeds']} | {p['pairs']} | {mean} | {ci} | {pv} | "
                         f"{p['completed']} / {p['reference_completed']} |")
    if not lines:
        return ""
    return ("\n### Paired comparisons\n\nEach law against `" + reference + "` on the same seeds "
            "(the same disturbance phases, initial conditions and noise), over the seeds where "
            "both flights define the metric: the mean of the differences (law − reference; "
            "negative: the law does better), its 95 % bootstrap interval, and the two-sided "
            "Wilcoxon signed-rank test's p-value.\n" + "\n".join(lines) + "\n")


def markdown(summary, title=None, runs=None, reference="agsmc"):
    lines = []
    if title:
        lines += [f"## {title}", ""]
    lines.append(NOTE)
    lines.append("")
    decimals = column_decimals(summary)
    metric = ci_metric(summary)
    at = next((i for i, (c, _, _) in enumerate(METRICS) if c == metric), None)
    group = None
    for row in ranked(summary):
        g = (row["scenario"], row["setting"])
        if g != group:
            group = g
            lines += ["", f"### {row['scenario']} — {row['setting']}", ""]
            header = ["rank", "guidance", "runs", "success"] + [f"{label} [{unit}]" for _, label, unit in METRICS]
            header.append("gain at cap")
            if at is not None:
                header.insert(5 + at, f"{METRICS[at][1]} 95 % CI [{METRICS[at][2]}]")
            lines.append("| " + " | ".join(header) + " |")
            lines.append("|" + "|".join(["---:", ":---", "---:", "---:"] + ["---:"] * (len(header) - 4)) + "|")
        cells = table_cells(row, decimals)
        cells[1] = f"`{cells[1]}`"
        if at is not None:
            cells.insert(5 + at, ci_cell(row, metric, decimals))
        lines.append("| " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    if runs is not None and metric is not None:
        text += paired_markdown(runs, summary, reference, metric, decimals)
    return text


def latex_escape(text):
    return (str(text).replace("\\", "\\textbackslash{}").replace("_", "\\_").replace("%", "\\%")
            .replace("&", "\\&").replace("#", "\\#"))


def latex(summary):
    out = ["% Generated by tools/campaign_report.py; needs \\usepackage{booktabs}.",
           "% Methods in rank order; each cell: mean $\\pm$ std (worst), no $\\pm$ where the runs agree.",
           ""]
    decimals = column_decimals(summary)
    group = None
    cols = "rlrr" + "r" * (len(METRICS) + 1)

    def close():
        out.extend(["\\bottomrule", "\\end{tabular}", "\\end{table}", ""])

    for row in ranked(summary):
        g = (row["scenario"], row["setting"])
        if g != group:
            if group is not None:
                close()
            group = g
            out += ["\\begin{table}", "\\centering",
                    f"\\caption{{{latex_escape(row['scenario'])}, {latex_escape(row['setting'])}: "
                    "mean $\\pm$ std (worst)}",
                    f"\\begin{{tabular}}{{{cols}}}", "\\toprule",
                    " & ".join(["Rank", "Guidance", "Runs", "Success"] +
                               [f"{latex_escape(label)} [{unit}]" for _, label, unit in METRICS] +
                               ["Gain at cap"]) + " \\\\",
                    "\\midrule"]
        success = f"{100 * row['success_rate']:.0f}\\,\\%"
        if row["degraded_runs"]:
            success += f" ({row['degraded_runs']} degraded)"
        cells = [str(row["rank"]), f"\\texttt{{{latex_escape(row['guidance'])}}}", str(row["runs"]), success]
        for col, _, _ in METRICS:
            c = cell(row, col, decimals)
            cells.append("--" if c == "–" else "$" + c.replace(" ± ", " \\pm ").replace("<", "{<}") + "$")
        cells.append(latex_escape(gain_cell(row, style.GAIN_LATEX)).replace("–", "--")
                     .replace("\\textbackslash{}", "\\"))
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
    # The units beside it, as every CSV of wayguide has them (docs/files.md): "" text, "1" counts.
    units = {col + suffix: (unit if suffix != "_n" else "1")
             for col, _, unit in METRICS
             for suffix in ("_mean", "_std", "_worst", "_n", "_ci_low", "_ci_high")}
    with open(os.path.splitext(path)[0] + ".units.json", "w") as f:
        json.dump({k: units.get(k, "" if k in TEXT_COLUMNS else "1") for k in keys}, f, indent=2)
        f.write("\n")


def campaign_name(folder):
    """The `name:` of the campaign file saved in the folder, or None."""
    try:
        with open(os.path.join(folder, "campaign.yaml"), encoding="utf-8") as f:
            for line in f:
                if line.startswith("name:"):
                    return line[5:].split("#")[0].strip().strip("'\"") or None
    except OSError:
        pass
    return None


def read_trajectories(folder):
    """{(scenario, setting, seed): [(method, {column without unit: list of floats})]} from
    DIR/trajectories/, the methods in the style table's order."""
    tdir = os.path.join(folder, "trajectories")
    by_setting = OrderedDict()
    if not os.path.isdir(tdir):
        return by_setting
    for f in sorted(os.listdir(tdir)):
        if f.endswith(".csv") and f.count("__") == 3:
            scenario, setting, method, seed = f[:-4].split("__")
            with open(os.path.join(tdir, f), newline="", encoding="utf-8-sig") as fh:
                rows = csv.reader(fh)
                header = [h.split("[")[0].strip() for h in next(rows, [])]
                body = [r for r in rows if r and _is_number(r[0])]
            columns = {h: [number(r[i]) if i < len(r) else math.nan for r in body]
                       for i, h in enumerate(header)}
            by_setting.setdefault((scenario, setting, seed), []).append((method, columns))
    for items in by_setting.values():
        items.sort(key=lambda x: (style.law_rank(x[0]), x[0]))
    return by_setting


def _is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def figure_steps(runs, summary, trajectories, out, formats, plt):
    """[(name, function that draws and saves one figure and returns the file names)]."""
    methods = style.sorted_laws(OrderedDict.fromkeys(r["guidance"] for r in runs))
    settings = list(OrderedDict.fromkeys(r["setting"] for r in runs))
    non_sweep = [s for s in settings if not any(r["parameter"] for r in runs if r["setting"] == s)]
    label_of = {col: f"{label} [{unit}]" for col, label, unit in METRICS}
    steps = []

    def box(metric):
        shown = non_sweep if non_sweep else settings[:1]
        fig, axes = plt.subplots(1, len(shown), figsize=(max(4.5, 0.45 * len(methods) * len(shown) + 1.5), 3.6),
                                 squeeze=False)
        for ax, setting in zip(axes[0], shown):
            data = [[number(r[metric]) for r in runs if r["setting"] == setting and r["guidance"] == m]
                    for m in methods]
            data = [[x for x in d if math.isfinite(x)] or [math.nan] for d in data]
            parts = ax.boxplot(data, labels=methods, showfliers=True, patch_artist=True, widths=0.6)
            for patch, m in zip(parts["boxes"], methods):
                colour, ls, marker, _ = style.law_style(m)
                patch.set(facecolor=colour, alpha=0.35, edgecolor=colour, linestyle=ls)
            for flier, m in zip(parts["fliers"], methods):
                colour, _, marker, _ = style.law_style(m)
                flier.set(marker=marker, markeredgecolor=colour, markersize=4)
            for median in parts["medians"]:
                median.set(color="black", lw=1.2)
            ax.set_title(setting, fontsize=9)
            ax.tick_params(axis="x", rotation=60, labelsize=7)
            if all(x > 0 for d in data for x in d if math.isfinite(x)):
                ax.set_yscale("log")
        axes[0][0].set_ylabel(label_of.get(metric, metric))
        return style.finish(fig, out, f"box_{metric}", formats)

    def sweep(p):
        rows = [s for s in summary if s["parameter"] == p]
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.4))
        for m in methods:
            pts = sorted((number(s["value"]), s["rms_tracking_error_m_mean"], s["success_rate"])
                         for s in rows if s["guidance"] == m)
            if not pts:
                continue
            kw = style.line_kwargs(m, len(pts), markers=len(pts))
            a1.plot([x for x, _, _ in pts], [y for _, y, _ in pts], **kw)
            a2.plot([x for x, _, _ in pts], [100 * z for _, _, z in pts], **kw)
        a1.set_xlabel(p)
        a1.set_ylabel("mean RMS error [m]")
        a1.set_yscale("log")
        a2.set_xlabel(p)
        a2.set_ylabel("success [%]")
        a2.set_ylim(-5, 105)
        if all(number(s["value"]) > 0 for s in rows):
            a1.set_xscale("log")
            a2.set_xscale("log")
        a1.legend(fontsize=7)
        return style.finish(fig, out, f"sweep_{p}", formats)

    def trajectory(key, items):
        scenario, setting, seed = key
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
        ref = items[0][1]
        a1.plot(ref["eta_x"], ref["eta_y"], label="reference η", **style.REFERENCE)
        a2.plot(ref["t"], ref["eta_z"], label="reference η", **style.REFERENCE)
        for method, d in items:
            kw = style.line_kwargs(method, len(d["t"]), lw=1.0)
            a1.plot(d["r_x"], d["r_y"], **kw)
            a2.plot(d["t"], d["r_z"], **kw)
        a1.set_xlabel("x [m]")
        a1.set_ylabel("y [m]")
        a1.axis("equal")
        a2.set_xlabel("t [s]")
        a2.set_ylabel("z [m]")
        a1.legend(fontsize=7)
        fig.suptitle(f"{scenario}, {setting}, {seed}", fontsize=9)
        return style.finish(fig, out, f"trajectories_{setting.replace('=', '_')}", formats)

    if settings:
        for metric in BOX_METRICS:
            steps.append((f"box_{metric}", lambda m=metric: box(m)))
    for p in OrderedDict.fromkeys(r["parameter"] for r in runs if r["parameter"]):
        steps.append((f"sweep_{p}", lambda p=p: sweep(p)))
    for key, items in trajectories.items():
        steps.append((f"trajectories_{key[1].replace('=', '_')}", lambda k=key, i=items: trajectory(k, i)))
    return steps


def main(argv=None):
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    ap.add_argument("folder", help="campaign output folder (holds runs.csv)")
    ap.add_argument("--out", help="where to write the tables and figures (default FOLDER/report)")
    ap.add_argument("--rank-by", default="rms_tracking_error_m", help="metric that ranks methods")
    ap.add_argument("--title", help="heading of the Markdown tables")
    ap.add_argument("--reference", default="agsmc",
                    help="the law the others are compared with on the same seeds (default agsmc)")
    ap.add_argument("--formats", help="figure formats, comma-separated: png, pdf, svg")
    ap.add_argument("-q", "--quiet", action="store_true", help="no progress lines (errors still)")
    ap.add_argument("--no-figures", action="store_true", help="no matplotlib figures")
    ap.add_argument("--no-html", action="store_true", help="no FOLDER/report.html")
    ap.add_argument("--shown-as", help="the folder's name in messages (default: FOLDER)")
    args = ap.parse_args(argv)
    shown = args.shown_as or args.folder
    runs_path = os.path.join(args.folder, "runs.csv")
    if not os.path.exists(runs_path):
        print(f"campaign_report: {runs_path} does not exist (run `wayguide campaign` first)", file=sys.stderr)
        return 2
    try:
        formats = style.figure_formats(args.formats)
    except ValueError as e:
        print(f"campaign_report: {e}", file=sys.stderr)
        return 2
    runs = read_runs(runs_path)
    if not runs:
        print(f"campaign_report: {runs_path} has no runs", file=sys.stderr)
        return 2
    if args.rank_by not in runs[0]:
        print(f"campaign_report: --rank-by {args.rank_by} is not a column of runs.csv", file=sys.stderr)
        return 2
    out = args.out or os.path.join(args.folder, "report")
    # The default report folder (or a new --out) is drawn whole beside it and then put in place:
    # an interrupted report leaves the earlier one. An existing --out folder may hold files of
    # the user's, so it is written in place.
    staged = args.out is None or not os.path.exists(out)
    final = out
    if staged:
        out = os.path.join(os.path.dirname(os.path.abspath(final)),
                           f".{os.path.basename(os.path.normpath(final))}.partial.{os.getpid()}")
        shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out, exist_ok=True)
    try:
        made, rows = write_report(args, runs, out, formats, shown)
        if staged:
            replace_folder(out, final)
    finally:
        if staged:
            shutil.rmtree(out, ignore_errors=True)
    n_fig = sum(1 for m in made if m != "report.html")
    if not args.quiet:
        print(f"campaign_report: {len(runs)} runs, {rows} rows -> "
              f"{os.path.join(shown, os.path.relpath(final, args.folder)) if not args.out else final} "
              f"({n_fig} figure files{', report.html' if 'report.html' in made else ''})", file=sys.stderr)
    return 0


def replace_folder(new, target):
    """Puts the whole folder `new` at `target`, the earlier `target` removed after."""
    old = None
    if os.path.exists(target):
        old = f"{new}.old"
        os.rename(target, old)
    os.rename(new, target)
    if old:
        shutil.rmtree(old, ignore_errors=True)


def write_report(args, runs, out, formats, shown):
    """The tables, figures and report.html; returns the names of what was made and the number
    of summary rows."""
    summary = aggregate(runs, args.rank_by)
    with open(os.path.join(out, "tables.md"), "w", encoding="utf-8") as f:
        f.write(markdown(summary, args.title, runs, args.reference))
    with open(os.path.join(out, "tables.tex"), "w", encoding="utf-8") as f:
        f.write(latex(summary))
    write_summary_csv(summary, os.path.join(out, "summary.csv"))
    trajectories = read_trajectories(args.folder)
    steps = []
    if not args.no_figures:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("campaign_report: matplotlib missing, no figures", file=sys.stderr)
        else:
            style.apply_matplotlib_style(plt)
            steps += figure_steps(runs, summary, trajectories, out, formats, plt)
    if not args.no_html:
        def html():
            import report_html

            decimals = column_decimals(summary)
            name = campaign_name(args.folder) or os.path.basename(os.path.normpath(shown))
            report_html.write_campaign_report(os.path.join(args.folder, "report.html"), name, runs,
                                              summary, METRICS, BOX_METRICS, trajectories,
                                              lambda row: table_cells(row, decimals))
            return ["report.html"]
        steps.append(("report.html", html))
    return style.run_steps("campaign_report", steps, quiet=args.quiet), len(summary)


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        print("campaign_report: interrupted; the earlier report, if any, is as it was",
              file=sys.stderr)
        sys.exit(130)
