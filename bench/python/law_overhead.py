#!/usr/bin/env python3
"""The cost of a guidance law written in Python, per guidance step: the paper's 40 s flight
(4,000 steps, no time series) flown by the built-in `unsupervised` law and by Python laws, the
runs interleaved, the median of several repetitions each. The built-in law, measured in the same
run, is the anchor of the ratio; the overhead per step is (Python − built-in) / steps.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/law_overhead.py [--repeats 7]
"""

import argparse
import statistics
import time

import wayguide


class Unsupervised(wayguide.Guidance):
    """The built-in unsupervised law, in Python: the smallest possible Python law."""

    def update(self, time, state, reference):
        return reference.position, reference.heading


class ErrorFeedback(wayguide.Guidance):
    """Reads the state and does numpy arithmetic, as a real law would."""

    def update(self, time, state, reference):
        error = reference.position - state.position
        rate = reference.velocity - state.velocity
        return reference.position + 0.5 * error + 0.2 * rate, reference.heading


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()

    scenario = wayguide.paper_scenario()
    laws = {"unsupervised (C++)": lambda: "unsupervised",
            "unsupervised (Python)": Unsupervised,
            "error feedback (Python, numpy)": ErrorFeedback}
    times = {name: [] for name in laws}
    steps = None
    for _ in range(args.repeats):
        for name, make in laws.items():
            law = make()
            start = time.perf_counter()
            flight = wayguide.run(scenario, law, timeseries=False)
            times[name].append(time.perf_counter() - start)
            steps = flight.metrics["steps"]
    anchor = statistics.median(times["unsupervised (C++)"])
    print(f"{steps} steps a flight, median of {args.repeats} flights each")
    print("| law | flight [ms] | per step [µs] | overhead per step [µs] | × built-in |")
    print("|---|---|---|---|---|")
    for name, t in times.items():
        median = statistics.median(t)
        print(f"| {name} | {median * 1e3:.1f} | {median / steps * 1e6:.2f} "
              f"| {(median - anchor) / steps * 1e6:.2f} | {median / anchor:.1f} |")


if __name__ == "__main__":
    main()
