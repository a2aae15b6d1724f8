"""report.html: the interactive report of a run folder or a campaign folder, in one file that
needs no network (plotly.js, as Debian's python3-plotly ships it, is inlined).

Used by plot_run.py (a `wayguide run` folder) and campaign_report.py (a `wayguide campaign`
folder), in their process: the data are read once. A run's report holds the 3-D paths with the
waypoints and the obstacles, a top view, the time series on one shared time axis (zooming one
zooms all: tracking error, commands r̄ and ψ̄, the switching gains κ and the super-twisting's α),
and the metrics table; a campaign's holds the ranked summary tables, the distribution of each
main metric per setting and method, the sweeps, and the recorded trajectories.

The page is deterministic (same data, same bytes), and records what its scripts did on the
<html> element: data-plots (plots drawn) and data-errors (errors caught), which the
headless-browser test reads beside the console.
"""
import html
import json
import math
import os

import numpy as np
import plotly.graph_objects as go
from plotly.offline import get_plotlyjs
from plotly.subplots import make_subplots

import campaign_stats as stats
import wayguide_style as style
from run_columns import GAIN_COLUMNS, column, gain_kind

MAX_POINTS = 2500  # per curve: a long flight is thinned for the browser, never the figures

CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; margin: 1.5em auto;
       max-width: 1400px; padding: 0 1em; color: #222; background: #fff; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; } h2 { font-size: 1.2em; margin-top: 1.6em; }
h3 { font-size: 1.0em; margin-top: 1.2em; }
p.note { color: #555; font-size: 0.9em; max-width: 75em; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0; }
th, td { border-bottom: 1px solid #ddd; padding: 0.25em 0.6em; text-align: right;
         white-space: nowrap; }
th { background: #f3f3f3; position: sticky; top: 0; }
td.text, th.text { text-align: left; }
div.plot { width: 100%; }
div.wide { overflow-x: auto; }
span.swatch { display: inline-block; width: 0.9em; height: 0.9em; margin-right: 0.3em;
              vertical-align: -0.1em; border-radius: 2px; }
"""

# Errors of any script of the page are counted on <html data-errors>; drawn plots on data-plots.
WATCH = """
(function () {
  var root = document.documentElement;
  root.dataset.errors = "0"; root.dataset.plots = "0";
  function fail(message) {
    root.dataset.errors = String(Number(root.dataset.errors) + 1);
    root.dataset.lastError = String(message);
  }
  window.addEventListener("error", function (e) { fail(e.message); });
  window.addEventListener("unhandledrejection", function (e) { fail(e.reason); });
  var error = console.error;
  console.error = function () { fail(Array.prototype.join.call(arguments, " ")); error.apply(console, arguments); };
  window.wayguidePlot = function (id, figure) {
    Plotly.newPlot(id, figure.data, figure.layout, {responsive: true, displaylogo: false})
      .then(function () { root.dataset.plots = String(Number(root.dataset.plots) + 1); },
            function (e) { fail(e); });
  };
})();
"""


def thin(n):
    """A stride that keeps at most MAX_POINTS of n samples."""
    return max(1, int(math.ceil(n / MAX_POINTS)))


def clean(a):
    """A list for JSON: NaN becomes null (a gap), numbers keep 6 significant digits."""
    return [None if not math.isfinite(x) else float(f"{x:.6g}") for x in np.asarray(a, dtype=float)]


class Page:
    def __init__(self, title):
        self.title = title
        self.parts = []
        self.count = 0

    def heading(self, text, level=2):
        self.parts.append(f"<h{level}>{html.escape(text)}</h{level}>")

    def note(self, text):
        self.parts.append(f'<p class="note">{html.escape(text)}</p>')

    def raw(self, text):
        self.parts.append(text)

    def plot(self, fig, height):
        self.count += 1
        div = f"plot{self.count}"
        fig.update_layout(height=height, template="plotly_white", margin=dict(l=60, r=20, t=40, b=40))
        figure = fig.to_plotly_json()
        text = json.dumps({"data": figure["data"], "layout": figure["layout"]},
                          cls=_Encoder, separators=(",", ":"), ensure_ascii=False)
        text = text.replace("</", "<\\/")
        self.parts.append(f'<div class="plot" id="{div}" style="height:{height}px"></div>\n'
                          f'<script>wayguidePlot("{div}", {text});</script>')

    def table(self, header, rows, text_columns=()):
        out = ['<div class="wide"><table><thead><tr>']
        for i, h in enumerate(header):
            cls = ' class="text"' if i in text_columns else ""
            out.append(f"<th{cls}>{html.escape(str(h))}</th>")
        out.append("</tr></thead><tbody>")
        for row in rows:
            out.append("<tr>")
            for i, cell in enumerate(row):
                cls = ' class="text"' if i in text_columns else ""
                out.append(f"<td{cls}>{cell}</td>")
            out.append("</tr>")
        out.append("</tbody></table></div>")
        self.parts.append("".join(out))

    def write(self, path):
        """Writes the page to a temporary beside `path`, renamed over it once whole: an
        interrupted write leaves the earlier page (or none), never part of one."""
        tmp = f"{path}.tmp.{os.getpid()}"
        try:
            with open(tmp, "w", encoding="utf-8") as f:
                f.write("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n")
                f.write(f"<title>{html.escape(self.title)}</title>\n<style>{CSS}</style>\n")
                f.write(f"<script>{WATCH}</script>\n<script>")
                f.write(get_plotlyjs())
                f.write("</script>\n</head>\n<body>\n")
                f.write("\n".join(self.parts))
                f.write("\n</body>\n</html>\n")
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)


class _Encoder(json.JSONEncoder):
    def default(self, o):
        if isinstance(o, np.ndarray):
            return clean(o)
        if isinstance(o, (np.floating, np.integer)):
            return None if not math.isfinite(float(o)) else o.item()
        return super().default(o)


def swatch(law):
    colour = style.law_style(law)[0]
    return f'<span class="swatch" style="background:{colour}"></span><code>{html.escape(law)}</code>'


def number_cell(text):
    """A CSV number as the table shows it: 4 significant digits, no e-notation for ordinary sizes."""
    try:
        x = float(text)
    except ValueError:
        return html.escape(text)
    if not math.isfinite(x):
        return "–"
    if x == int(x) and abs(x) < 1e9 and "." not in text and "e" not in text.lower():
        return str(int(x))
    return html.escape(style.plain_number(x, 4))


def law_line(law, width=1.6):
    colour, _, marker, dash = style.law_style(law)
    return dict(color=colour, width=width, dash=dash)


# ---- obstacles as plotly shapes ------------------------------------------------------------------

def box_mesh(o):
    (x0, y0, z0), (x1, y1, z1) = o["min"], o["max"]
    x = [x0, x1, x1, x0, x0, x1, x1, x0]
    y = [y0, y0, y1, y1, y0, y0, y1, y1]
    z = [z0, z0, z0, z0, z1, z1, z1, z1]
    i = [0, 0, 4, 4, 0, 0, 3, 3, 0, 0, 1, 1]
    j = [1, 2, 5, 6, 1, 5, 2, 6, 3, 7, 2, 6]
    k = [2, 3, 6, 7, 5, 4, 6, 7, 7, 4, 6, 5]
    return x, y, z, i, j, k


def cylinder_mesh(o, n=20):
    cx, cy, r = o["center"][0], o["center"][1], o["radius"]
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    x = np.concatenate([cx + r * np.cos(a), cx + r * np.cos(a)])
    y = np.concatenate([cy + r * np.sin(a), cy + r * np.sin(a)])
    z = np.concatenate([np.full(n, o["z_min"]), np.full(n, o["z_max"])])
    i, j, k = [], [], []
    for s in range(n):
        t = (s + 1) % n
        i += [s, t]
        j += [t, n + t]
        k += [n + s, n + s]
    return x, y, z, i, j, k


def sphere_mesh(o, n=12):
    c, r = o["center"], o["radius"]
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, n), np.linspace(0, np.pi, n // 2))
    pts = np.column_stack([(c[0] + r * np.cos(u) * np.sin(v)).ravel(),
                           (c[1] + r * np.sin(u) * np.sin(v)).ravel(),
                           (c[2] + r * np.cos(v)).ravel()])
    return pts[:, 0], pts[:, 1], pts[:, 2], None, None, None


def obstacle_traces(env):
    traces = []
    first = {}
    for o in env.get("obstacles", []):
        kind = o["type"]
        mesh = {"box": box_mesh, "cylinder": cylinder_mesh}.get(kind, sphere_mesh)(o)
        x, y, z, i, j, k = mesh
        extra = dict(i=i, j=j, k=k) if i is not None else dict(alphahull=0)
        traces.append(go.Mesh3d(x=x, y=y, z=z, color=style.OBSTACLE_COLOURS.get(kind, "#999"),
                                opacity=0.35, flatshading=True, name=f"obstacle ({kind})",
                                legendgroup="obstacles", showlegend=kind not in first,
                                hoverinfo="name", **extra))
        first[kind] = True
    return traces


def obstacle_shapes(env):
    shapes = []
    for o in env.get("obstacles", []):
        colour = style.OBSTACLE_COLOURS.get(o["type"], "#999")
        if o["type"] == "box":
            (x0, y0, _), (x1, y1, _) = o["min"], o["max"]
            shapes.append(dict(type="rect", x0=x0, y0=y0, x1=x1, y1=y1, fillcolor=colour,
                               opacity=0.45, line=dict(width=0), layer="below"))
        else:
            cx, cy, r = o["center"][0], o["center"][1], o["radius"]
            shapes.append(dict(type="circle", x0=cx - r, y0=cy - r, x1=cx + r, y1=cy + r,
                               fillcolor=colour, opacity=0.45, line=dict(width=0), layer="below"))
    return shapes


# ---- a run folder --------------------------------------------------------------------------------

def tracking_error_of(d):
    return np.sqrt((d["r_x"] - d["eta_x"]) ** 2 + (d["r_y"] - d["eta_y"]) ** 2 +
                   (d["r_z"] - d["eta_z"]) ** 2)


def paths_3d(runs, waypoints, env):
    fig = go.Figure()
    for t in obstacle_traces(env):
        fig.add_trace(t)
    laws = style.sorted_laws(runs)
    first = runs[laws[0]]
    s = thin(len(first["t"]))
    fig.add_trace(go.Scatter3d(x=first["eta_x"][::s], y=first["eta_y"][::s], z=first["eta_z"][::s],
                               mode="lines", name="reference η",
                               line=dict(color="black", width=2, dash="dash")))
    for law in laws:
        d = runs[law]
        s = thin(len(d["t"]))
        fig.add_trace(go.Scatter3d(x=d["r_x"][::s], y=d["r_y"][::s], z=d["r_z"][::s], mode="lines",
                                   name=law, legendgroup=law, line=law_line(law, 4),
                                   customdata=d["t"][::s],
                                   hovertemplate=law + "<br>t = %{customdata:.2f} s<br>"
                                   "x = %{x:.3f}, y = %{y:.3f}, z = %{z:.3f} m<extra></extra>"))
    if waypoints is not None and len(waypoints):
        fig.add_trace(go.Scatter3d(x=waypoints[:, 0], y=waypoints[:, 1], z=waypoints[:, 2],
                                   mode="markers+text", name="waypoints",
                                   text=[str(i + 1) for i in range(len(waypoints))],
                                   textposition="top center",
                                   marker=dict(size=6, color="gold", symbol="diamond",
                                               line=dict(color="black", width=1))))
    fig.update_layout(scene=dict(xaxis_title="x [m]", yaxis_title="y [m]", zaxis_title="z [m]",
                                 aspectmode="data"),
                      legend=dict(orientation="h", y=-0.02), title="3-D paths")
    return fig


def top_view(runs, waypoints, env):
    fig = go.Figure()
    laws = style.sorted_laws(runs)
    first = runs[laws[0]]
    s = thin(len(first["t"]))
    fig.add_trace(go.Scatter(x=first["eta_x"][::s], y=first["eta_y"][::s], mode="lines",
                             name="reference η", showlegend=False,
                             line=dict(color="black", width=1.2, dash="dash")))
    for law in laws:
        d = runs[law]
        s = thin(len(d["t"]))
        _, _, marker, _ = style.law_style(law)
        fig.add_trace(go.Scatter(x=d["r_x"][::s], y=d["r_y"][::s], mode="lines", name=law,
                                 legendgroup=law, showlegend=False, line=law_line(law)))
    if waypoints is not None and len(waypoints):
        fig.add_trace(go.Scatter(x=waypoints[:, 0], y=waypoints[:, 1], mode="markers",
                                 name="waypoints", showlegend=False,
                                 marker=dict(size=11, color="gold", symbol="star",
                                             line=dict(color="black", width=1))))
    fig.update_layout(shapes=obstacle_shapes(env), title="top view", xaxis_title="x [m]",
                      yaxis_title="y [m]", yaxis=dict(scaleanchor="x", scaleratio=1))
    return fig


def time_series(runs):
    """One figure, one time axis: tracking error, the commands, each adaptive gain."""
    laws = style.sorted_laws(runs)
    rows = [("‖r − η‖ [m]", lambda d: tracking_error_of(d), None),
            ("r̄1 [m]", lambda d: d["command_x"], None), ("r̄2 [m]", lambda d: d["command_y"], None),
            ("r̄3 [m]", lambda d: d["command_z"], None), ("ψ̄ [rad]", lambda d: d["command_psi"], None)]
    for kind in ("kappa", "alpha"):
        if any(gain_kind(runs[law]) == kind for law in laws):
            for key, label, unit in GAIN_COLUMNS[kind]:
                rows.append((f"{label} [{unit}]", lambda d, key=key: column(d, key), kind))
    fig = make_subplots(rows=len(rows), cols=1, shared_xaxes=True, vertical_spacing=0.012,
                        subplot_titles=None)
    for r, (label, get, kind) in enumerate(rows, start=1):
        for law in laws:
            d = runs[law]
            if kind and gain_kind(d) != kind:
                continue
            y = get(d)
            s = thin(len(y))
            fig.add_trace(go.Scatter(x=d["t"][::s], y=y[::s], mode="lines", name=law,
                                     legendgroup=law, showlegend=(r == 1), line=law_line(law, 1.2),
                                     hovertemplate=law + ": %{y:.4g}<extra></extra>"), row=r, col=1)
        fig.update_yaxes(title_text=label, title_font=dict(size=11), row=r, col=1)
    fig.update_xaxes(title_text="t [s]", row=len(rows), col=1)
    fig.update_layout(hovermode="x", legend=dict(orientation="h", y=1.0, yanchor="bottom", x=0.5,
                                                 xanchor="center"),
                      title=dict(text="time series (zoom one, all follow; click a law to hide it)",
                                 y=0.995, yanchor="top"))
    return fig, len(rows)


def write_run_report(path, runs, waypoints, env, summary_header, summary_rows, title="run"):
    page = Page(f"wayguide run: {title}")
    laws = style.sorted_laws(runs)
    page.raw(f"<h1>wayguide run: {html.escape(title)}</h1>")
    page.note("Guidance laws: " + ", ".join(laws) + ". Each law keeps its colour and line style "
              "in every plot and in the PNG/PDF figures beside this file; a click on a legend "
              "entry hides or shows it, a drag zooms, a double click resets.")
    if summary_header:
        page.heading("metrics")
        cells = []
        for row in summary_rows:
            cells.append([swatch(row[0]) if i == 0 else number_cell(c) for i, c in enumerate(row)])
        page.table(summary_header, cells, text_columns=(0, 1))
    page.heading("paths")
    page.plot(paths_3d(runs, waypoints, env), 640)
    page.plot(top_view(runs, waypoints, env), 560)
    page.heading("time series")
    fig, n = time_series(runs)
    page.plot(fig, 140 * n + 120)
    page.write(path)


# ---- a campaign folder ---------------------------------------------------------------------------

def write_campaign_report(path, name, runs, summary, metrics, box_metrics, trajectories,
                          summary_cells):
    """runs: runs.csv rows; summary: campaign_report.aggregate(); metrics: (column, label, unit);
    trajectories: {(scenario, setting, seed): [(method, {column: array})]}; summary_cells(row)
    gives the table cells of one summary row (the Markdown table's)."""
    page = Page(f"wayguide campaign: {name}")
    methods = style.sorted_laws(dict.fromkeys(r["guidance"] for r in runs))
    page.raw(f"<h1>wayguide campaign: {html.escape(name)}</h1>")
    page.note(f"{len(runs)} runs; methods " + ", ".join(methods) + ". Each cell: mean ± standard "
              "deviation (worst) over the runs where the metric is defined, methods in rank order "
              "(success rate, then the mean of the ranking metric). TV: total variation of each "
              "command (chattering). Gain at cap: runs whose adaptive gain (κ, or the "
              "super-twisting's α) ends at its ceiling.")
    page.heading("summary")
    header = ["rank", "guidance", "runs", "success"] + [f"{label} [{unit}]" for _, label, unit in metrics]
    header.append("gain at cap")
    group = None
    table = []

    def flush():
        if table:
            page.table(header, table, text_columns=(1,))

    for row in stats.ranked(summary):
        g = (row["scenario"], row["setting"])
        if g != group:
            flush()
            table = []
            group = g
            page.heading(f"{row['scenario']} — {row['setting']}", 3)
        cells = [html.escape(c) for c in summary_cells(row)]
        cells[1] = swatch(row["guidance"])
        table.append(cells)
    flush()
    settings = list(dict.fromkeys(r["setting"] for r in runs))
    page.heading("distributions per setting")
    for metric in box_metrics:
        label = next((f"{lab} [{unit}]" for col, lab, unit in metrics if col == metric), metric)
        fig = go.Figure()
        for m in methods:
            xs, ys = [], []
            for r in runs:
                if r["guidance"] != m:
                    continue
                v = stats.number(r.get(metric, ""))
                if math.isfinite(v):
                    xs.append(r["setting"])
                    ys.append(v)
            colour = style.law_style(m)[0]
            fig.add_trace(go.Box(x=xs, y=ys, name=m, legendgroup=m, marker_color=colour,
                                 boxpoints="all", jitter=0.4, pointpos=0, marker_size=3,
                                 line_width=1.2))
        positive = all(v > 0 for t in fig.data for v in t.y) if fig.data else False
        fig.update_layout(boxmode="group", title=label, yaxis_title=label,
                          yaxis_type="log" if positive else "linear",
                          xaxis=dict(categoryorder="array", categoryarray=settings))
        page.plot(fig, 460)
    params = list(dict.fromkeys(r["parameter"] for r in runs if r["parameter"]))
    if params:
        page.heading("sweeps")
    for p in params:
        fig = make_subplots(rows=1, cols=2, subplot_titles=("mean RMS error [m]", "success [%]"))
        rows = [s for s in summary if s["parameter"] == p]
        for m in methods:
            pts = sorted((stats.number(s["value"]), s["rms_tracking_error_m_mean"], s["success_rate"])
                         for s in rows if s["guidance"] == m)
            if not pts:
                continue
            colour, _, _, dash = style.law_style(m)
            x = [a for a, _, _ in pts]
            fig.add_trace(go.Scatter(x=x, y=[b for _, b, _ in pts], mode="lines+markers", name=m,
                                     legendgroup=m, line=dict(color=colour, dash=dash)), row=1, col=1)
            fig.add_trace(go.Scatter(x=x, y=[100 * c for _, _, c in pts], mode="lines+markers",
                                     name=m, legendgroup=m, showlegend=False,
                                     line=dict(color=colour, dash=dash)), row=1, col=2)
        fig.update_xaxes(title_text=p)
        fig.update_yaxes(type="log", row=1, col=1)
        fig.update_yaxes(range=[-5, 105], row=1, col=2)
        fig.update_layout(title=f"sweep of {p}")
        page.plot(fig, 420)
    if trajectories:
        page.heading("trajectories (one seed per setting)")
    for (scenario, setting, seed), items in trajectories.items():
        fig = make_subplots(rows=1, cols=2, specs=[[{"type": "scene"}, {"type": "xy"}]],
                            subplot_titles=("3-D path", "z against time"), column_widths=[0.55, 0.45])
        ref = items[0][1]
        s = thin(len(ref["t"]))
        fig.add_trace(go.Scatter3d(x=ref["eta_x"][::s], y=ref["eta_y"][::s], z=ref["eta_z"][::s],
                                   mode="lines", name="reference η",
                                   line=dict(color="black", width=2, dash="dash")), row=1, col=1)
        fig.add_trace(go.Scatter(x=ref["t"][::s], y=ref["eta_z"][::s], mode="lines",
                                 name="reference η", showlegend=False,
                                 line=dict(color="black", width=1, dash="dash")), row=1, col=2)
        for method, d in sorted(items, key=lambda x: (style.law_rank(x[0]), x[0])):
            s = thin(len(d["t"]))
            fig.add_trace(go.Scatter3d(x=d["r_x"][::s], y=d["r_y"][::s], z=d["r_z"][::s],
                                       mode="lines", name=method, legendgroup=method,
                                       line=law_line(method, 4)), row=1, col=1)
            fig.add_trace(go.Scatter(x=d["t"][::s], y=d["r_z"][::s], mode="lines", name=method,
                                     legendgroup=method, showlegend=False,
                                     line=law_line(method, 1.2)), row=1, col=2)
        fig.update_layout(title=f"{scenario}, {setting}, {seed}",
                          scene=dict(aspectmode="data", xaxis_title="x [m]", yaxis_title="y [m]",
                                     zaxis_title="z [m]"))
        fig.update_xaxes(title_text="t [s]", row=1, col=2)
        fig.update_yaxes(title_text="z [m]", row=1, col=2)
        page.plot(fig, 480)
    page.write(path)
