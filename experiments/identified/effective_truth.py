#!/usr/bin/python3
"""The paper scenario's effective input-referred disturbance bound, measured on the true state.

Flies the paper's vehicle, inner loops and disturbance holding the hover point (0, 0, 1, 0)
(`unsupervised` guidance: r̄ = η, constant once the reference has settled) with no sensor
noise, and computes from the true state in timeseries.csv, with the nominal gains of eqs (6)–(7),

    d_i = (q̈_i + c_i q̇_i − k_i (u_i − q_i)) / k_i     (k = K3 or K1,33, c = K4 or K2,33)

(q̈ by central differences of the logged velocity; ψ̇ by central differences of ψ). This is
the disturbance the guidance must reject: the applied force and torque *and* what the torque
does through the attitude (the tilt it causes turns thrust sideways). Prints max ‖d‖ and each
channel's max |d_i| over t in [T0, end]. Optionally also along a mission flight's truth log.

    experiments/identified/effective_truth.py [--wayguide build/wayguide] [--log TIMESERIES]
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
K = [3.0, 3.0, 3.0, 3.0]   # K3 (x, y, z), K1,33
C = [4.5, 4.5, 4.5, 4.5]   # K4, K2,33


def unwrap(a):
    out = [a[0]]
    for x in a[1:]:
        d = x - out[-1]
        d -= 2 * math.pi * round(d / (2 * math.pi))
        out.append(out[-1] + d)
    return out


def diff(t, y):
    return [(y[min(i + 1, len(y) - 1)] - y[max(i - 1, 0)]) /
            (t[min(i + 1, len(y) - 1)] - t[max(i - 1, 0)]) for i in range(len(y))]


def bound(log, t0):
    with open(log) as f:
        rows = list(csv.DictReader(f))
    col = lambda name: [float(r[name]) for r in rows]
    t = col("t")
    q = [col("r_x"), col("r_y"), col("r_z"), unwrap(col("alpha3"))]
    qd = [col("v_x"), col("v_y"), col("v_z"), None]
    qd[3] = diff(t, q[3])
    u = [col("command_x"), col("command_y"), col("command_z"), col("command_psi")]
    d = []
    for i in range(4):
        qdd = diff(t, qd[i])
        d.append([(qdd[k] + C[i] * qd[i][k] - K[i] * (u[i][k] - q[i][k])) / K[i]
                  for k in range(len(t))])
    keep = [k for k in range(1, len(t) - 1) if t[k] >= t0]
    norm = max(math.sqrt(sum(d[i][k] ** 2 for i in range(4))) for k in keep)
    per = [max(abs(d[i][k]) for k in keep) for i in range(4)]
    return norm, per


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--wayguide", default=os.path.join(ROOT, "build", "wayguide"))
    ap.add_argument("--log", help="also measure along this truth timeseries.csv (a mission)")
    ap.add_argument("--t0", type=float, default=10.0, help="start of the hover window, s")
    a = ap.parse_args()
    with open(os.path.join(ROOT, "experiments", "paper", "scenario.yaml")) as f:
        sc = yaml.safe_load(f)
    sc.update(name="hover", seed=1)
    sc["simulation"]["duration"] = 60.0
    sc["waypoints"]["list"] = [[0, 0, 1, 0]]
    sc["guidance"] = {"laws": ["unsupervised"]}
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "hover.yaml")
        with open(path, "w") as f:
            yaml.safe_dump(sc, f)
        out = os.path.join(tmp, "run")  # beside the scenario: run writes only a folder of its own
        p = subprocess.run([a.wayguide, "run", path, "--out", out, "--no-plots",
                            "--reproducible"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
        if p.returncode != 0:
            sys.exit(p.stderr)
        norm, per = bound(os.path.join(out, "unsupervised", "timeseries.csv"), a.t0)
    print(f"hover, t >= {a.t0:g} s: max ||d|| = {norm:.4f}; per channel max |d_i| "
          f"(x, y, z, heading) = " + ", ".join(f"{v:.4f}" for v in per))
    if a.log:
        norm, per = bound(a.log, 0.5)
        print(f"{a.log}: max ||d|| = {norm:.4f}; per channel = " +
              ", ".join(f"{v:.4f}" for v in per))


if __name__ == "__main__":
    main()
