#!/usr/bin/env python3
"""Identify the reduced closed-loop model from a shipped flight log (PX4's ULog sample,
tests/data/px4-ulog), then fly the paper's scenario with the AGSMC designed on that model, beside
the AGSMC designed on the nominal one.

    PYTHONPATH=build/python /usr/bin/python3 examples/identify_and_fly.py [--quick]
"""

import argparse
import pathlib
import tempfile

import wayguide

ROOT = pathlib.Path(__file__).resolve().parents[1]
LOG = ROOT / "tests" / "data" / "px4-ulog" / "sample_log_small.ulg"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="10 s flights")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as out:
        # The sample's setpoint barely moves, so the whole log is used (no motion detection).
        model = wayguide.identify(LOG, format="ulog", detect_motion=False, out=out)
        print(f"identified ({model['structure']}) from {LOG.name}:")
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
        print("(The sample is another vehicle, hovering: a model identified from it does not fit "
              "the paper's vehicle, and the AGSMC designed on it may fail; with a log of the "
              "vehicle that flies, docs/identification.md shows the model tracking it.)")


if __name__ == "__main__":
    main()
