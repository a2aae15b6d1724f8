#!/usr/bin/python3
"""The same tuning for every guidance law: one seeded random search, one budget, one training set.

    experiments/tuning/tune.py [--wayguide build/wayguide] [--out results/tuning-protocol]
                               [--laws agsmc,mpc,...] [--quick] [-j N]

For each law of search.yaml: `budget` candidates (the defaults first, then draws from the law's
ranges, from a stream seeded by `seed` and the law's name) are flown on the training seeds under
every condition, in one campaign; a candidate's cost is the mean over its runs of the RMS
tracking error, with `penalty` for a run that does not complete. The cheapest candidate is the
tuned one. The defaults and the tuned parameters are then flown on the held-out seeds (a second
campaign) and written to OUT:
  tables.md            per law: defaults and tuned side by side on the held-out seeds (success,
                       mean RMS error with its 95 % bootstrap interval), the training cost, the
                       tuned parameters
  tuned/<law>.yaml     the paper scenario with the tuned guidance.<law> (`wayguide run` flies it)
  training/<law>/, held_out/<law>/   the campaigns (runs.csv)
--quick: 3 candidates, one training and one held-out seed, the first waypoint within 8 s.
--reuse: a campaign already flown into OUT with the same file is read again, not flown; one
         interrupted there is resumed (its finished runs kept).
"""
import argparse
import csv
import math
import os
import random
import subprocess
import sys
import zlib

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "tools"))
import campaign_stats as stats  # noqa: E402


def fail(message):
    sys.exit(f"tune.py: {message}")


def draw(template, rng):
    """The template with every range replaced by a draw (depth-first, in key order)."""
    if isinstance(template, dict):
        if set(template) == {"log"}:
            a, b = template["log"]
            return float(math.exp(rng.uniform(math.log(a), math.log(b))))
        if set(template) == {"range"}:
            a, b = template["range"]
            return float(rng.uniform(a, b))
        if set(template) == {"choice"}:
            return rng.choice(template["choice"])
        return {k: draw(v, rng) for k, v in template.items()}
    if isinstance(template, list):
        return [draw(v, rng) for v in template]
    return template


def rounded(value):
    """Parameters as a reader would write them: 4 significant digits."""
    if isinstance(value, float):
        return float(f"{value:.4g}")
    if isinstance(value, dict):
        return {k: rounded(v) for k, v in value.items()}
    if isinstance(value, list):
        return [rounded(v) for v in value]
    return value


def campaign_file(path, name, law, seeds, candidates, search, quick):
    scenario = os.path.join(REPO, "experiments", "paper", "scenario.yaml")
    settings = []
    for i, params in enumerate(candidates):
        for c in search["conditions"]:
            s = dict(c.get("set") or {})
            s["disturbances"] = search["disturbances"]
            s[f"guidance.{law}"] = params
            settings.append({"name": f"c{i:02d}_{c['name']}", "set": s})
    doc = {"name": name, "scenarios": [scenario], "methods": [law], "seeds": seeds,
           "settings": settings}
    if quick:
        doc["quick"] = {"seeds": len(seeds) if isinstance(seeds, list) else 1, "waypoints": 1,
                        "duration": 8, "settings": [s["name"] for s in settings]}
    with open(path, "w", encoding="utf-8") as f:
        yaml.safe_dump(doc, f, sort_keys=False)


def fly(wayguide, file, out, jobs, quick, reuse=False):
    saved = os.path.join(out, "campaign.yaml")
    if reuse and os.path.exists(os.path.join(out, "runs.csv")) and os.path.exists(saved):
        # The same campaign flown before (its file saved beside its runs): read it again.
        with open(file, encoding="utf-8") as a, open(saved, encoding="utf-8") as b:
            if yaml.safe_load(a) == yaml.safe_load(b):
                with open(os.path.join(out, "runs.csv"), newline="", encoding="utf-8") as f:
                    return list(csv.DictReader(f))
    cmd = [wayguide, "campaign", file, "--out", out, "-j", str(jobs), "--progress", "never",
           "--no-plots"]
    if quick:
        cmd.append("--quick")
    if reuse and os.path.exists(os.path.join(out, "journal.csv")):
        cmd.append("--resume")  # an interrupted campaign: its finished runs are kept
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode not in (0, 1):  # 1: some runs did not complete, which is data here
        fail(f"{' '.join(cmd)} failed ({done.returncode}): {done.stderr.strip()}")
    with open(os.path.join(out, "runs.csv"), newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def cost(runs, penalty):
    values = [float(r["rms_tracking_error_m"]) if r["status"] == "completed" else penalty
              for r in runs]
    return sum(values) / len(values)


def by_candidate(runs):
    out = {}
    for r in runs:
        out.setdefault(int(r["setting"].split("_", 1)[0][1:]), []).append(r)
    return out


def scenario_with(law, params):
    with open(os.path.join(REPO, "experiments", "paper", "scenario.yaml"), encoding="utf-8") as f:
        doc = yaml.safe_load(f)
    doc["name"] = f"paper_{law}_tuned"
    doc["guidance"] = {"laws": [law], law: params}
    return doc


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--wayguide", default=os.path.join(REPO, "build", "wayguide"))
    ap.add_argument("--search", default=os.path.join(HERE, "search.yaml"))
    ap.add_argument("--out", default=os.path.join(REPO, "results", "tuning-protocol"))
    ap.add_argument("--laws", help="comma-separated subset of search.yaml's laws")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--reuse", action="store_true",
                    help="read a campaign's runs again where the same campaign was flown into OUT")
    args = ap.parse_args()
    if not os.access(args.wayguide, os.X_OK):
        fail(f"{args.wayguide} is not an executable (build it, or give --wayguide)")
    with open(args.search, encoding="utf-8") as f:
        search = yaml.safe_load(f)
    for key in ("budget", "seed", "penalty", "training_seeds", "held_out_seeds", "conditions",
                "laws"):
        if key not in search:
            fail(f"{args.search} has no '{key}'")
    laws = list(search["laws"])
    if args.laws:
        wanted = args.laws.split(",")
        unknown = [l for l in wanted if l not in laws]
        if unknown:
            fail(f"--laws: {', '.join(unknown)} not in {args.search} (it has {', '.join(laws)})")
        laws = wanted
    budget = 3 if args.quick else int(search["budget"])
    training = search["training_seeds"][:1] if args.quick else search["training_seeds"]
    held = search["held_out_seeds"]
    held = [held["first"]] if args.quick else (
        list(range(held["first"], held["first"] + held["count"])) if isinstance(held, dict)
        else held)
    for sub in ("training", "held_out", "tuned", "campaigns"):
        os.makedirs(os.path.join(args.out, sub), exist_ok=True)

    rows = []
    for n, law in enumerate(laws, start=1):
        rng = random.Random(zlib.crc32(f"{search['seed']}:{law}".encode()))
        candidates = [{}] + [draw(search["laws"][law], rng) for _ in range(budget - 1)]
        candidates = [rounded(c) for c in candidates]
        print(f"tune.py: {n}/{len(laws)} {law}: {budget} candidates x {len(training)} seeds x "
              f"{len(search['conditions'])} conditions", file=sys.stderr, flush=True)
        file = os.path.join(args.out, "campaigns", f"{law}_training.yaml")
        campaign_file(file, f"tune_{law}", law, training, candidates, search, args.quick)
        runs = fly(args.wayguide, file, os.path.join(args.out, "training", law), args.jobs,
                   args.quick, args.reuse)
        costs = {i: cost(rs, search["penalty"]) for i, rs in by_candidate(runs).items()}
        best = min(costs, key=lambda i: (costs[i], i))
        tuned = candidates[best]
        file = os.path.join(args.out, "campaigns", f"{law}_held_out.yaml")
        campaign_file(file, f"held_out_{law}", law, held, [{}, tuned], search, args.quick)
        held_runs = by_candidate(fly(args.wayguide, file, os.path.join(args.out, "held_out", law),
                                     args.jobs, args.quick, args.reuse))
        with open(os.path.join(args.out, "tuned", f"{law}.yaml"), "w", encoding="utf-8") as f:
            f.write(f"# {law} tuned by experiments/tuning/tune.py (candidate {best} of {budget}, "
                    f"training cost {costs[best]:.4g} m; defaults {costs[0]:.4g} m)\n")
            yaml.safe_dump(scenario_with(law, tuned), f, sort_keys=False)
        rows.append((law, costs[0], costs[best], best, tuned, held_runs[0], held_runs[1]))

    def summary(rs, name):
        ok = sum(r["status"] == "completed" for r in rs)
        rms = [float(r["rms_tracking_error_m"]) for r in rs if r["status"] == "completed"]
        mean = sum(rms) / len(rms) if rms else math.nan
        lo, hi = stats.bootstrap_ci(rms, name)
        ci = f" [{lo:.4f}, {hi:.4f}]" if math.isfinite(lo) else ""
        return f"{100 * ok / len(rs):.0f} %", (f"{mean:.4f}{ci}" if rms else "–")

    lines = [
        f"Every law tuned alike: {budget} evaluations of one seeded random search (its defaults "
        f"first), training seeds {', '.join(map(str, training))} under the conditions "
        f"{', '.join(c['name'] for c in search['conditions'])} (cost: mean RMS error, "
        f"{search['penalty']} m for a run that does not complete); then defaults and tuned on "
        f"the held-out seeds {held[0]}–{held[-1]} under the same conditions ({len(held) * len(search['conditions'])} runs "
        "each). RMS error: mean over the completed runs, with its 95 % bootstrap interval.",
        "",
        "| law | defaults: success | defaults: RMS error [m] | tuned: success | tuned: RMS "
        "error [m] | training cost, defaults → tuned [m] | tuned parameters |",
        "|:---|---:|---:|---:|---:|---:|:---|"]
    for law, c0, cb, best, tuned, d_runs, t_runs in rows:
        ds, dr = summary(d_runs, f"{law}|defaults")
        ts, tr = summary(t_runs, f"{law}|tuned")
        params = "defaults" if best == 0 else "`" + yaml.safe_dump(
            tuned, default_flow_style=True, width=1000).strip() + "`"
        lines.append(f"| `{law}` | {ds} | {dr} | {ts} | {tr} | {c0:.4f} → {cb:.4f} | {params} |")
    with open(os.path.join(args.out, "tables.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    print(f"tune.py: {len(rows)} laws -> {args.out}/tables.md, {args.out}/tuned/", file=sys.stderr)


if __name__ == "__main__":
    main()
