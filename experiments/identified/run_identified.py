#!/usr/bin/python3
"""The identify-and-fly loop at several sensor-noise levels (experiments/identified/README.md).

For each noise level and seed:
  1. an excitation flight (PRBS around the hover point, calm) and the paper scenario's mission
     with the AGSMC on the nominal design, both with the guidance seeing noisy measurements
     (`measurement:`); their timeseries.csv record what the guidance saw;
  2. `wayguide identify` the excitation log for the gains, with `--rho-from` the mission log for
     d̂ and ρ̂ (both fitted on the measured columns);
  3. a new mission flight (another seed, the same noise) with four designs: the nominal one, the
     identified gains with κ(0) = 0, the identified gains with κ(0) from ρ̂
     (`kappa0_from_rho: {margin: 1.0}`), and, for comparison, κ(0) from the raw max ‖d̂‖;
  4. without the excitation flight: `wayguide identify` the mission log itself, the gains fitted
     with a disturbance of two sinusoids (`--disturbance-sinusoids 2`), and the new flight on
     that model with κ(0) from its ρ̂.

Writes OUT/runs.csv (one row per flight) and OUT/tables.md (the tables of docs/results.md).
Runs `wayguide` as a program with an argument list (no shell).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
OWN = "own log, disturbance model, kappa0 from rho"
ROOT = os.path.dirname(os.path.dirname(HERE))
BASE_NOISE = {"position_noise": 0.01, "velocity_noise": 0.02, "heading_noise": 0.01,
              "heading_rate_noise": 0.02}


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return p.returncode, p.stdout + p.stderr


def scenario(level, seed, model=None, kappa=None):
    with open(os.path.join(ROOT, "experiments", "paper", "scenario.yaml")) as f:
        sc = yaml.safe_load(f)
    sc["name"] = "identified"
    sc["seed"] = seed
    sc["guidance"] = {"laws": ["agsmc"], "agsmc": dict(sc["guidance"]["agsmc"])}
    if level > 0:
        sc["measurement"] = {k: v * level for k, v in BASE_NOISE.items()}
    if model:
        sc["guidance_model"] = {"from_file": os.path.abspath(model)}
    if kappa is not None:
        sc["guidance"]["agsmc"]["kappa0_from_rho"] = kappa
    return sc


def excitation(level, seed):
    sc = {"name": "excitation", "seed": seed,
          "simulation": {"end": "fixed_duration", "duration": 60.0},
          "waypoints": {"list": [[0, 0, 1, 0]]}, "disturbances": [],
          "guidance": {"laws": ["excitation"],
                       "excitation": {"type": "prbs", "amplitude": [0.1, 0.1, 0.1, 0.1],
                                      "prbs_hold": 1.2, "seed": seed}}}
    if level > 0:
        sc["measurement"] = {k: v * level for k, v in BASE_NOISE.items()}
    return sc


def fly(wayguide, sc, out, law="agsmc"):
    # The scenario beside the output folder: `wayguide run` replaces only a folder of its own.
    os.makedirs(os.path.dirname(out), exist_ok=True)
    path = out + ".yaml"
    with open(path, "w") as f:
        yaml.safe_dump(sc, f, sort_keys=False)
    rc, text = run([wayguide, "run", path, "-g", law, "--out", out, "--no-plots",
                    "--reproducible"])
    if rc not in (0, 1):  # 1: flown, but the mission did not complete (metrics.json says why)
        return {"status": "refused", "reason": text.strip().splitlines()[-1]}
    with open(os.path.join(out, law, "metrics.json")) as f:
        m = json.load(f)
    return {"status": m["status"], "reason": m.get("reason", ""),
            "rms": m.get("rms_tracking_error_m"),
            "first5": m.get("max_tracking_error_first_5s_m"),
            "reached": m.get("waypoints_reached")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--wayguide", default=os.path.join(ROOT, "build", "wayguide"))
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "identified"))
    ap.add_argument("--levels", default="0,0.5,1,2",
                    help="noise levels, times (1 cm, 2 cm/s, 0.01 rad, 0.02 rad/s)")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--quick", action="store_true", help="level 1, one seed")
    ap.add_argument("--tables-only", action="store_true",
                    help="only remake OUT/tables.md from OUT/runs.csv")
    a = ap.parse_args()
    levels = [1.0] if a.quick else [float(x) for x in a.levels.split(",")]
    if a.tables_only:
        with open(os.path.join(a.out, "runs.csv")) as f:
            rows = list(csv.DictReader(f))
        for r in rows:
            r["noise_level"] = float(r["noise_level"])
            for k in ("rho", "rho_old", "rms", "first5", "rho_own"):
                r[k] = float(r[k]) if r.get(k) not in (None, "") else None
        levels = sorted({r["noise_level"] for r in rows})
        with open(os.path.join(a.out, "tables.md"), "w") as f:
            f.write(tables(rows, levels))
        print(open(os.path.join(a.out, "tables.md")).read())
        return
    seeds = range(1, 2 if a.quick else a.seeds + 1)
    rows = []
    for level in levels:
        for seed in seeds:
            d = os.path.join(a.out, f"noise{level:g}", f"seed{seed}")
            ex = fly(a.wayguide, excitation(level, seed), os.path.join(d, "excitation_flight"),
                     law="excitation")
            first = fly(a.wayguide, scenario(level, seed), os.path.join(d, "log_flight"))
            ident = os.path.join(d, "ident")
            log = os.path.join(d, "log_flight", "agsmc", "timeseries.csv")
            ex_log = os.path.join(d, "excitation_flight", "excitation", "timeseries.csv")
            rc, text = run([a.wayguide, "identify", ex_log, "--window", "3,60", "--model", "paper",
                            "--disturbance-sinusoids", "0", "--no-motion-detect", "--rho-from", log,
                            "--out", ident, "-q"])
            base = {"noise_level": level, "seed": seed, "log_flight": first["status"]}
            if rc != 0:
                rows.append(dict(base, design="identify_failed", status="-", reason=text.strip()))
                continue
            with open(os.path.join(ident, "model.yaml")) as f:
                model = yaml.safe_load(f)
            # The bound as identify computed it before: max ‖d̂‖ from the fit's 4 Hz smoothing.
            old_ident = os.path.join(d, "ident_4hz")
            run([a.wayguide, "identify", ex_log, "--window", "3,60", "--model", "paper",
                 "--disturbance-sinusoids", "0", "--no-motion-detect",
                 "--rho-from", log, "--disturbance-cutoff", "4", "--out", old_ident, "-q"])
            with open(os.path.join(old_ident, "model.yaml")) as f:
                model["rho_old"] = yaml.safe_load(f)["rho_max"]
            ch = model["channels"]
            base.update(rho=model["rho"], rho_max=model["rho_max"], rho_old=model["rho_old"],
                        bounds=" ".join(f"{ch[c]['disturbance_bound']:.4f}"
                                        for c in ("x", "y", "z", "heading")),
                        k_x=ch["x"]["stiffness"], c_x=ch["x"]["damping"])
            model_file = os.path.join(ident, "model.yaml")
            second = seed + 1000  # a new flight, not the one identified on
            designs = [("nominal", scenario(level, second)),
                       ("identified, kappa0=0", scenario(level, second, model_file)),
                       ("identified, kappa0 from rho", scenario(level, second, model_file,
                                                                {"margin": 1.0})),
                       ("identified, kappa0 from old rho", scenario(
                           level, second, model_file, {"margin": 1.0, "rho": model["rho_old"]}))]
            for name, sc in designs:
                r = fly(a.wayguide, sc, os.path.join(d, name.replace(" ", "_").replace(",", "")))
                rows.append(dict(base, design=name, **r))
                print(f"noise x{level:g} seed {seed}: {name:32s} {r['status']:10s} "
                      f"rho {model['rho']:.4f} (old: max at 4 Hz {model['rho_old']:.4f})", file=sys.stderr)
            # The mission's own log, with the disturbance model.
            own = os.path.join(d, "ident_own_log")
            rc, text = run([a.wayguide, "identify", log, "--model", "paper",
                            "--disturbance-cutoff", "0.5", "--disturbance-sinusoids", "2",
                            "--out", own, "-q"])
            if rc != 0:
                rows.append(dict(base, design=OWN, status="identify_failed", reason=text.strip()))
                continue
            own_file = os.path.join(own, "model.yaml")
            with open(own_file) as f:
                own_model = yaml.safe_load(f)
            och = own_model["channels"]
            r = fly(a.wayguide, scenario(level, second, own_file, {"margin": 1.0}),
                    os.path.join(d, "own_log_kappa0_from_rho"))
            rows.append(dict(base, design=OWN, rho_own=own_model["rho"],
                             k_own=" ".join(f"{och[c]['stiffness']:.3f}"
                                            if och[c].get("identified", True) else "-"
                                            for c in ("x", "y", "z", "heading")), **r))
            print(f"noise x{level:g} seed {seed}: {OWN:32s} {r['status']:10s} "
                  f"rho {own_model['rho']:.4f}", file=sys.stderr)
    os.makedirs(a.out, exist_ok=True)
    keys = ["noise_level", "seed", "design", "status", "rms", "first5", "reached", "rho",
            "rho_max", "rho_old", "bounds", "k_x", "c_x", "rho_own", "k_own", "log_flight",
            "reason"]
    with open(os.path.join(a.out, "runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)
    with open(os.path.join(a.out, "tables.md"), "w") as f:
        f.write(tables(rows, levels))
    print(open(os.path.join(a.out, "tables.md")).read())


def mean(v):
    v = [x for x in v if x is not None and not (isinstance(x, float) and math.isnan(x))]
    return sum(v) / len(v) if v else float("nan")


def tables(rows, levels):
    out = ["| noise (× 1 cm, 2 cm/s, 0.01 rad, 0.02 rad/s) | ρ̂ = ‖b‖ (mean) | old ρ̂: max ‖d̂‖ "
           "at 4 Hz (mean) | design | completed | RMS error [m] (completed) | "
           "max error first 5 s [m] (completed) |",
           "|---|---|---|---|---|---|---|"]
    designs = ["nominal", "identified, kappa0=0", "identified, kappa0 from rho",
               "identified, kappa0 from old rho"]
    for level in levels:
        at = [r for r in rows if r["noise_level"] == level and "rho" in r]
        for d in designs:
            rs = [r for r in at if r["design"] == d]
            if not rs:
                continue
            ok = [r for r in rs if r["status"] == "completed"]
            refused = sum(r["status"] == "refused" for r in rs)
            done = f"{len(ok)}/{len(rs)}" + (f" ({refused} refused)" if refused else "")
            out.append(f"| {level:g} | {mean([r['rho'] for r in rs]):.3f} | "
                       f"{mean([r['rho_old'] for r in rs]):.3f} | {d} | {done} | "
                       f"{mean([r['rms'] for r in ok]):.4f} | "
                       f"{mean([r['first5'] for r in ok]):.3f} |")
    out += ["", "Each channel's bound b_i (mean over the seeds) against the effective truth "
            "(max |d_i| on the true state at hover, effective_truth.py):", "",
            "| noise | b_x | b_y | b_z | b_ψ |", "|---|---|---|---|---|"]
    for level in levels:
        bs = [[float(x) for x in r["bounds"].split()] for r in rows
              if r["noise_level"] == level and r["design"] == "nominal" and r.get("bounds")]
        if bs:
            out.append(f"| {level:g} | " + " | ".join(
                f"{mean([b[i] for b in bs]):.3f}" for i in range(4)) + " |")
    out.append("| truth | 0.110 | 0.110 | 0.067 | 0.114 |")
    out += ["", "Without the excitation flight: identified on the mission's own log with a "
            "disturbance of two sinusoids, κ(0) from that ρ̂ (truth: ρ = 0.167; gains of an "
            "excitation flight 3.13, 3.28, 3.09, 3.08):", "",
            "| noise | ρ̂ (mean) | stiffness x, y, z, ψ (mean) | completed | RMS error [m] "
            "(completed) | max error first 5 s [m] (completed) |",
            "|---|---|---|---|---|---|"]
    for level in levels:
        rs = [r for r in rows if r["noise_level"] == level and r["design"] == OWN]
        if not rs:
            continue
        ok = [r for r in rs if r["status"] == "completed"]
        ks = [r["k_own"].split() for r in rs if r.get("k_own")]
        k_mean = ", ".join(
            f"{mean([float(k[i]) for k in ks if k[i] != '-']):.2f}" for i in range(4)) if ks else "-"
        out.append(f"| {level:g} | {mean([r.get('rho_own') for r in rs]):.3f} | {k_mean} | "
                   f"{len(ok)}/{len(rs)} | {mean([r['rms'] for r in ok]):.4f} | "
                   f"{mean([r['first5'] for r in ok]):.3f} |")
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    main()
