"""The one figure style of wayguide's plotting scripts (plot_run.py, campaign_report.py,
plot_identify.py, report_html.py), and what they share: the file formats, progress lines, the
adaptive gain's symbol per law.

Every guidance law has one colour, line style and marker in every figure of a run and of a
campaign, static or interactive. Two laws whose curves coincide (asmc and agsmc on the paper's
scenario, where the global term vanishes) stay both visible: asmc is dashed and drawn over agsmc's
solid line, and each law's markers sit at its own offset along the curve.
"""
import os
import sys
import zlib

# law: (colour, matplotlib line style, marker, plotly dash)
LAWS = {
    "agsmc": ("#1f77b4", "-", "o", "solid"),
    "asmc": ("#ff7f0e", "--", "x", "dash"),
    "agsmc_unit": ("#2ca02c", "-", "s", "solid"),
    "smc_fixed": ("#9467bd", "-.", "^", "dashdot"),
    "super_twisting": ("#d62728", "-", "D", "solid"),
    "mpc": ("#8c564b", "-", "v", "solid"),
    "mpc-do": ("#e377c2", ":", "P", "dot"),
    "unsupervised": ("#7f7f7f", "-", "*", "solid"),
    "agsmc_capped": ("#17becf", "-", "h", "solid"),
    "agsmc_id": ("#393b79", "-", "<", "solid"),
    "agsmc_leak": ("#637939", "-", ">", "solid"),
    "asmc_capped": ("#17becf", "--", "p", "dash"),
    "asmc_id": ("#393b79", "--", "d", "dash"),
    "asmc_leak": ("#637939", "--", "8", "dash"),
}
# Laws not in the table (a Python guidance, a new plug-in): a colour from the name, the same in
# every figure.
EXTRA_COLOURS = ["#17becf", "#393b79", "#637939", "#8c6d31", "#843c39", "#7b4173"]
EXTRA_MARKERS = ["h", "<", ">", "p", "d", "8", "H"]
ORDER = list(LAWS)

COMMAND = "#bcbd22"  # a law's commands r̄, ψ̄ beside its flown path (fig2)
REFERENCE = {"color": "black", "ls": (0, (4, 3)), "lw": 1.0}
WAYPOINT = {"marker": "*", "s": 90, "facecolor": "gold", "edgecolor": "black", "linewidths": 0.6}
OBSTACLE_COLOURS = {"box": "#9e9e9e", "cylinder": "#4a7c3a", "sphere": "#a0522d"}

# The adaptive gain's symbol: the AGSMC family's switching gains κ, the super-twisting's α.
GAIN_SYMBOL = {"kappa": "κ", "alpha": "α"}
GAIN_LATEX = {"kappa": r"$\kappa$", "alpha": r"$\alpha$"}


def law_style(law):
    """(colour, line style, marker, plotly dash) of a guidance law."""
    if law in LAWS:
        return LAWS[law]
    h = zlib.crc32(law.encode("utf-8"))
    return (EXTRA_COLOURS[h % len(EXTRA_COLOURS)], "-", EXTRA_MARKERS[h % len(EXTRA_MARKERS)],
            "solid")


def law_rank(law):
    """Drawing order: a law later in the table is drawn over an earlier one (asmc over agsmc)."""
    return ORDER.index(law) if law in ORDER else len(ORDER)


def line_kwargs(law, n_points, lw=1.3, markers=8):
    """matplotlib keywords for a law's curve of n_points samples: colour, line style, about
    `markers` markers at an offset of the law's own, and a z-order that puts asmc over agsmc."""
    colour, ls, marker, _ = law_style(law)
    spacing = max(1, n_points // max(1, markers))
    slot = law_rank(law) if law in ORDER else zlib.crc32(law.encode("utf-8")) % 8
    offset = (slot * spacing) // (len(ORDER) + 1)
    return {"color": colour, "ls": ls, "lw": lw, "marker": marker, "ms": 4.5,
            "markevery": (offset, spacing), "markerfacecolor": "none" if marker != "x" else colour,
            "zorder": 2 + 0.1 * law_rank(law), "label": law}


def sorted_laws(laws):
    """Laws in the table's order, then the others by name: legends read the same everywhere."""
    return sorted(laws, key=lambda m: (law_rank(m), m))


def figure_formats(argument=None):
    """The formats to write each figure in: --formats, else $WAYGUIDE_FIGURE_FORMATS, else PNG and
    PDF. Raises ValueError naming an unknown one."""
    text = argument or os.environ.get("WAYGUIDE_FIGURE_FORMATS") or "png,pdf"
    formats = [f.strip().lower() for f in text.split(",") if f.strip()]
    for f in formats:
        if f not in ("png", "pdf", "svg"):
            raise ValueError(f"figure format '{f}' is not one of png, pdf, svg")
    return formats or ["png"]


def apply_matplotlib_style(plt):
    plt.rcParams.update({
        "figure.dpi": 100, "savefig.dpi": 150, "font.size": 9, "axes.titlesize": 10,
        "axes.labelsize": 9, "legend.fontsize": 8, "axes.grid": True, "grid.alpha": 0.3,
        # Text stays text in PDF and SVG (selectable, searchable, editable in a paper).
        "pdf.fonttype": 42, "svg.fonttype": "none",
        # Dates and tool names out of the files: the same figure gives the same bytes.
        "svg.hashsalt": "wayguide", "path.simplify": True,
    })


def save(fig, folder, stem, formats):
    """Writes fig as folder/stem.<format> for each format; returns the file names."""
    names = []
    for f in formats:
        name = f"{stem}.{f}"
        metadata = {"Creator": None, "Producer": None, "CreationDate": None} if f == "pdf" else (
            {"Creator": None, "Date": None} if f == "svg" else {"Software": None})
        fig.savefig(os.path.join(folder, name), format=f, metadata=metadata)
        names.append(name)
    return names


def finish(fig, folder, stem, formats, rect=None):
    """Lays `fig` out (tight, within `rect` when given), writes it with save() and closes it;
    returns the file names. The callers have chosen matplotlib's backend already."""
    import matplotlib.pyplot as plt  # after the caller's matplotlib.use()
    if rect is None:
        fig.tight_layout()
    else:
        fig.tight_layout(rect=rect)
    names = save(fig, folder, stem, formats)
    plt.close(fig)
    return names


class Progress:
    """Progress lines on stderr: "plot_run: plotting 3/15: fig4_paths". Plain lines when stderr is
    not a terminal (a log, `| tee`), one line rewritten in place on a terminal."""

    def __init__(self, tool, total, stream=None, quiet=False):
        self.tool, self.total, self.done, self.quiet = tool, total, 0, quiet
        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty()

    def step(self, what):
        self.done += 1
        if self.quiet:
            return
        line = f"{self.tool}: plotting {self.done}/{self.total}: {what}"
        if self.tty:
            self.stream.write("\r\033[K" + line)
        else:
            self.stream.write(line + "\n")
        self.stream.flush()

    def finish(self):
        if self.tty and self.done and not self.quiet:
            self.stream.write("\n")
            self.stream.flush()


def run_steps(tool, steps, quiet=False):
    """Runs each `(name, make)` of `steps` in order with a progress line (Progress), and returns
    the lists the `make()`s return, joined (the files each wrote)."""
    progress = Progress(tool, len(steps), quiet=quiet)
    made = []
    for what, make in steps:
        progress.step(what)
        made += make()
    progress.finish()
    return made


def decimals_for(values, digits=3, most=6):
    """Decimal places that show the smallest non-zero magnitude among values with `digits`
    significant digits (a column of a table shares them), at most `most`."""
    import math

    small = [abs(v) for v in values if v is not None and math.isfinite(v) and v != 0]
    if not small:
        return 0
    return max(0, min(most, digits - 1 - math.floor(math.log10(min(small)))))


def plain_number(x, digits=3):
    """x with `digits` significant digits and never an exponent: 0.0587, 214, 12345."""
    import math

    if not math.isfinite(x):
        return "–"
    if x == 0:
        return "0"
    d = max(0, digits - 1 - math.floor(math.log10(abs(x))))
    return f"{x:.{d}f}"
