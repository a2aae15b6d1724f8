#!/usr/bin/env python3
"""Fly an identification (PRBS excitation) flight, identify the reduced closed-loop model from
its log, then fly the paper's scenario with the AGSMC designed on that model, beside the AGSMC
designed on the nominal one. (The shipped PX4 ULog sample hovers: its fit is rank-deficient and
identify refuses it, rather than write a model with non-finite standard errors.)

    PYTHONPATH=build/python /usr/bin/python3 examples/identify_and_fly.py [--quick]
"""

import argparse
import csv
import math
import pathlib
import tempfile

import wayguide

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXCITATION = """
name: excitation
simulation: {end: fixed_duration, duration: 30.0}
waypoints: {list: [[0, 0, 1, 0]]}
disturbances: []
guidance:
  laws: [excitation]
  excitation: {type: prbs, amplitude: [0.1, 0.1, 0.1, 0.1], prbs_hold: 1.2, seed: 1}
"""


def write_log(flight, path):
    """The flight's time series as a timeseries.csv (the columns of `wayguide run`)."""
    names = list(flight.timeseries)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in zip(*(flight.timeseries[n] for n in names)):
            w.writerow(["" if isinstance(v, float) and math.isnan(v) else repr(float(v))
                        for v in row])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="10 s flights")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as out:
        scenario_file = pathlib.Path(out) / "excitation.yaml"
        scenario_file.write_text(EXCITATION)
        log = pathlib.Path(out) / "timeseries.csv"
        write_log(wayguide.run(wayguide.load_scenario(scenario_file), "excitation"), log)
        model = wayguide.identify(log, format="wayguide", out=out)
        print(f"identified ({model['structure']}) from a 30 s excitation flight:")
        for channel in ("x", "y", "z", "heading"):
            c = model["channels"][channel]
            print(f"  {channel:8s} stiffness {c['stiffness']:.3f}  damping {c['damping']:.3f}  "
                  f"NRMSE {c['nrmse_position']:.3f}")
        print(f"  rho {model['rho']:.3f}; {len(model.get('warnings', []))} warnings, e.g. "
              f"{model['warnings'][1] if len(model.get('warnings', [])) > 1 else '-'}")

        nominal = wayguide.paper_scenario()
        identified = wayguide.paper_scenario()
        identified.set("guidance_model", {"from_file": str(pathlib.Path(out) / "model.yaml")})
        if args.quick:
            nominal.set("simulation.duration", 10.0)
            identified.set("simulation.duration", 10.0)
        print("| guidance model | status | waypoints | RMS error [m] | kappa final |")
        print("|---|---|---|---|---|")
        for label, scenario in (("nominal", nominal), ("identified", identified)):
            f = wayguide.run(scenario, "agsmc", timeseries=False)
            m = f.metrics
            kappa = ", ".join(f"{k:.3g}" for k in m["kappa_final"])
            print(f"| {label} | {f.status} | {m['waypoints_reached']}/{m['waypoints_total']} "
                  f"| {m['rms_tracking_error_m']:.4f} | {kappa} |")


if __name__ == "__main__":
    main()
