#!/usr/bin/env bash
# The main job: set up and build, then fly the paper's scenario with every guidance law this build
# has, writing tables, time series and figures to results/paper/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
laws=$(build/wayguide run --list-guidance | cut -f1 | grep -v '^excitation$' | paste -sd, -)
build/wayguide run experiments/paper/scenario.yaml --guidance "$laws" --out results/paper
echo "results: results/paper/summary.md and results/paper/figures/" >&2
