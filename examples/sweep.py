#!/usr/bin/env python3
"""A parameter sweep from Python: the reference filter's pole against the AGSMC and the
unsupervised guidance on the paper's scenario, printed as a table.

    PYTHONPATH=build/python /usr/bin/python3 examples/sweep.py [--quick]
"""

import argparse

import wayguide


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="10 s flights, two poles")
    args = parser.parse_args()

    poles = [0.5, 1.0] if args.quick else [0.5, 0.75, 1.0, 1.5, 2.0]
    laws = ["agsmc", "unsupervised"]
    print(f"| pole [rad/s] | {' | '.join(f'{law} RMS error [m]' for law in laws)} | waypoints |")
    print("|---|" + "---|" * len(laws) + "---|")
    for pole in poles:
        scenario = wayguide.paper_scenario()
        scenario.set("reference.pole", pole)
        if args.quick:
            scenario.set("simulation.duration", 10.0)
        flights = [wayguide.run(scenario, law, timeseries=False) for law in laws]
        errors = " | ".join(f"{f.metrics['rms_tracking_error_m']:.4f}" for f in flights)
        reached = ", ".join(f"{f.metrics['waypoints_reached']}/{f.metrics['waypoints_total']}"
                            for f in flights)
        print(f"| {pole} | {errors} | {reached} |")


if __name__ == "__main__":
    main()
