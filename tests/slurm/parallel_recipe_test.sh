#!/usr/bin/env bash
# The GNU parallel recipe (scripts/slurm/parallel-campaign.sh): three shards of a small campaign
# on this machine, merged, against the single run's runs.csv. Exit status 77 (skipped, with the
# reason) where GNU parallel is not installed.
#
#   tests/slurm/parallel_recipe_test.sh WAYGUIDE_BINARY REPO_DIR
set -uo pipefail
wayguide="$1"
repo="$2"
command -v parallel > /dev/null || { echo "SKIPPED: GNU parallel is not installed (apt-get install parallel)"; exit 77; }
tmp="$(mktemp -d /tmp/wayguide-parallel.XXXXXX)"
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/campaign.yaml" << YAML
name: recipe
scenarios: [$repo/experiments/paper/scenario.yaml]
methods: [agsmc, super_twisting, unsupervised]
seeds: {first: 1, count: 3}
settings:
  - name: phases
    set:
      simulation.duration: 3
      disturbances: [{type: sum_of_sines, random_phases: true,
                      force: [{amplitude: 0.2, angular_frequency: 1}]}]
YAML
"$wayguide" campaign "$tmp/campaign.yaml" -j 1 --progress never -o "$tmp/single" 2> "$tmp/log" ||
  { cat "$tmp/log"; echo "FAILED: the single run"; exit 1; }
WAYGUIDE="$wayguide" "$repo/scripts/slurm/parallel-campaign.sh" "$tmp/campaign.yaml" "$tmp/out" 3 \
  -- -j 2 >> "$tmp/log" 2>&1 || { cat "$tmp/log"; echo "FAILED: the recipe"; exit 1; }
cmp "$tmp/single/runs.csv" "$tmp/out/runs.csv" || { echo "FAILED: runs.csv differs"; exit 1; }
echo "PASSED: 3 shards under GNU parallel, merged, give the single run's runs.csv byte for byte"
