#!/usr/bin/python3
"""Figures of a planned mission (plan.json from `wayguide plan`): a top view and a 3-D view of the
obstacles, the places, the planned path and its waypoints; optionally the flown path of one or
more runs (timeseries.csv from `wayguide run`) laid over them.

usage: plot_plan.py PLAN.json [--flown LABEL=TIMESERIES.csv ...] [--formats png,pdf,svg] --out DIR

writes DIR/plan_top.* and DIR/plan_3d.* in each of --formats (default $WAYGUIDE_FIGURE_FORMATS,
else png,pdf); a flown path labelled with a guidance law's name has that law's style
(tools/wayguide_style.py).
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402

import wayguide_style as style  # noqa: E402


def flown_kwargs(label, n):
    kw = style.line_kwargs(label, n, lw=1.0)
    kw["label"] = f"flown: {label}"
    return kw


def read_flown(path):
    xs, ys, zs = [], [], []
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        ix, iy, iz = (header.index(c) for c in ("r_x", "r_y", "r_z"))
        for row in rows:
            xs.append(float(row[ix]))
            ys.append(float(row[iy]))
            zs.append(float(row[iz]))
    return xs, ys, zs


def planned_path(plan):
    pts = [plan["start"]["position"]] + [w["position"] for w in plan["waypoints"]]
    return [p[0] for p in pts], [p[1] for p in pts], [p[2] for p in pts]


def top_view(plan, flown, out, formats):
    fig, ax = plt.subplots(figsize=(7, 7))
    for o in plan["obstacles"]:
        if o["type"] == "box":
            (x0, y0, _), (x1, y1, z1) = o["min"], o["max"]
            ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color="0.55", alpha=0.8))
            ax.text((x0 + x1) / 2, (y0 + y1) / 2, f"{z1:g} m", ha="center", va="center", fontsize=7)
        elif o["type"] == "cylinder":
            ax.add_patch(Circle(o["center"], o["radius"], color="tab:green", alpha=0.8))
        else:
            ax.add_patch(Circle(o["center"][:2], o["radius"], color="tab:brown", alpha=0.6))
    x, y, _ = planned_path(plan)
    ax.plot(x, y, "--", color="black", lw=1.2, label=f"planned ({plan['total_length_m']:.1f} m)")
    wx = [w["position"][0] for w in plan["waypoints"] if w["place"] is None]
    wy = [w["position"][1] for w in plan["waypoints"] if w["place"] is None]
    ax.plot(wx, wy, ".", color="black", ms=4, label="intermediate waypoints")
    for label, (fx, fy, _) in flown:
        ax.plot(fx, fy, **flown_kwargs(label, len(fx)))
    s = plan["start"]["position"]
    ax.plot(s[0], s[1], "k^", ms=9, label="start")
    order = {place: k + 1 for k, place in enumerate(plan["order"])}
    for i, p in enumerate(plan["places"]):
        px, py, _ = p["position"]
        ax.plot(px, py, "o", color="tab:red", ms=8)
        h = p["heading"]
        ax.arrow(px, py, 0.5 * math.cos(h), 0.5 * math.sin(h), color="tab:red", width=0.02)
        ax.annotate(f"{p['name']} ({order.get(i, '?')})", (px, py), textcoords="offset points",
                    xytext=(6, 6), fontsize=9)
    if "bounds" in plan:
        lo, hi = plan["bounds"]["min"], plan["bounds"]["max"]
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x (east) [m]")
    ax.set_ylabel("y (north) [m]")
    kind = "exact" if plan["exact"] else "heuristic"
    ax.set_title(f"Planned mission, top view ({plan['planner']}, {kind} order, seed {plan['seed']})")
    ax.legend(loc="upper left", fontsize=8)
    return style.finish(fig, out, "plan_top", formats)


def cylinder_mesh(cx, cy, r, z0, z1):
    import numpy as np

    t = np.linspace(0, 2 * np.pi, 24)
    z = np.array([z0, z1])
    T, Z = np.meshgrid(t, z)
    return cx + r * np.cos(T), cy + r * np.sin(T), Z


def box_faces(lo, hi):
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    c = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    idx = [(0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (1, 2, 6, 5), (0, 3, 7, 4)]
    return [[c[i] for i in f] for f in idx]


def view_3d(plan, flown, out, formats):
    import numpy as np
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(projection="3d")
    for o in plan["obstacles"]:
        if o["type"] == "box":
            ax.add_collection3d(Poly3DCollection(box_faces(o["min"], o["max"]), facecolor="0.6",
                                                 edgecolor="0.3", alpha=0.35, lw=0.3))
        elif o["type"] == "cylinder":
            X, Y, Z = cylinder_mesh(o["center"][0], o["center"][1], o["radius"], o["z_min"], o["z_max"])
            ax.plot_surface(X, Y, Z, color="tab:green", alpha=0.35, lw=0)
        else:
            u, v = np.mgrid[0:2 * np.pi:16j, 0:np.pi:8j]
            c, r = o["center"], o["radius"]
            ax.plot_surface(c[0] + r * np.cos(u) * np.sin(v), c[1] + r * np.sin(u) * np.sin(v),
                            c[2] + r * np.cos(v), color="tab:brown", alpha=0.4, lw=0)
    x, y, z = planned_path(plan)
    ax.plot(x, y, z, "--", color="black", lw=1.2, label="planned")
    for label, (fx, fy, fz) in flown:
        ax.plot(fx, fy, fz, **flown_kwargs(label, len(fx)))
    for p in plan["places"]:
        ax.scatter(*p["position"], color="tab:red", s=30)
        ax.text(*p["position"], " " + p["name"], fontsize=8)
    s = plan["start"]["position"]
    ax.scatter(*s, color="k", marker="^", s=50)
    if "bounds" in plan:
        lo, hi = plan["bounds"]["min"], plan["bounds"]["max"]
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(lo[2], hi[2])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title("Planned mission, 3-D")
    ax.legend(loc="upper left", fontsize=8)
    return style.finish(fig, out, "plan_3d", formats)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("plan")
    ap.add_argument("--flown", action="append", default=[],
                    help="LABEL=timeseries.csv of a run to overlay (repeatable)")
    ap.add_argument("--formats", help="figure formats, comma-separated: png, pdf, svg")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    try:
        formats = style.figure_formats(args.formats)
    except ValueError as e:
        print(f"plot_plan.py: {e}", file=sys.stderr)
        return 2
    style.apply_matplotlib_style(plt)
    with open(args.plan) as f:
        plan = json.load(f)
    flown = []
    for item in args.flown:
        label, _, path = item.partition("=")
        if not path:
            label, path = os.path.basename(os.path.dirname(item)) or item, item
        flown.append((label, read_flown(path)))
    os.makedirs(args.out, exist_ok=True)
    progress = style.Progress("plot_plan.py", 2)
    progress.step("plan_top")
    written = top_view(plan, flown, args.out, formats)
    progress.step("plan_3d")
    written += view_3d(plan, flown, args.out, formats)
    progress.finish()
    print(f"plot_plan.py: wrote {', '.join(written)} to {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
