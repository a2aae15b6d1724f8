#!/usr/bin/env python3
"""A guidance law written in Python, flown in the same simulator as the AGSMC and compared with
it on the paper's scenario (the paper's sinusoidal disturbance).

The law corrects the position command by the tracking error, a proportional-derivative outer
loop around the inner loops:  r̄ = η + kp (η − r) + kd (η̇ − ṙ),  ψ̄ = η4.

    PYTHONPATH=build/python /usr/bin/python3 examples/python_law.py [--quick]
"""

import argparse

import numpy as np

import wayguide


class ErrorFeedback(wayguide.Guidance):
    name = "error_feedback"

    def __init__(self, kp=1.0, kd=0.5):
        self.kp, self.kd = kp, kd

    def update(self, time, state, reference):
        error = reference.position - state.position
        error_rate = reference.velocity - state.velocity
        return reference.position + self.kp * error + self.kd * error_rate, reference.heading


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="10 s flights")
    args = parser.parse_args()

    scenario = wayguide.paper_scenario()
    if args.quick:
        scenario.set("simulation.duration", 10.0)
    flights = [wayguide.run(scenario, law) for law in ("agsmc", ErrorFeedback(), "unsupervised")]
    print("| guidance | status | waypoints | RMS error [m] | max error [m] | max |z error| [m] |")
    print("|---|---|---|---|---|---|")
    for f in flights:
        m, ts = f.metrics, f.timeseries
        z_error = np.abs(ts["r_z"] - ts["eta_z"]).max()
        print(f"| {f.guidance} | {f.status} | {m['waypoints_reached']}/{m['waypoints_total']} "
              f"| {m['rms_tracking_error_m']:.4f} | {m['max_tracking_error_m']:.4f} "
              f"| {z_error:.4f} |")


if __name__ == "__main__":
    main()
