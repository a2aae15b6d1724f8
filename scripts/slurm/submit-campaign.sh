#!/usr/bin/env bash
# Splits a campaign over a SLURM cluster: a job array of N shards and a merge job that waits for
# all of them.
#
#   scripts/slurm/submit-campaign.sh CAMPAIGN OUT N [wayguide campaign options...] [-- sbatch options...]
#
# e.g.  scripts/slurm/submit-campaign.sh experiments/comparison/campaign.yaml results/comparison 16
#       scripts/slurm/submit-campaign.sh experiments/comparison/campaign.yaml /scratch/cmp 8 --quick -- --partition=short
#
# OUT must be on a file system every node sees. Each task flies one shard with as many threads as
# it has CPUs (sbatch's --cpus-per-task), into OUT/shards/K-of-N; the merge job writes OUT/runs.csv.
# WAYGUIDE names the executable (default: build/wayguide beside this checkout, else `wayguide` on
# PATH). Prints the two job ids: ARRAY_JOB MERGE_JOB.
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,14p' "$0" >&2
  exit 2
fi
here="$(cd "$(dirname "$0")" && pwd)"
campaign="$(realpath "$1")"
out="$(realpath -m "$2")"
n="$3"
shift 3
case "$n" in '' | *[!0-9]* | 0) echo "submit-campaign: N must be a whole number >= 1, got '$n'" >&2; exit 2 ;; esac
args=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do args+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
sbatch_opts=("$@")

wayguide="${WAYGUIDE:-}"
if [ -z "$wayguide" ]; then
  if [ -x "$here/../../build/wayguide" ]; then wayguide="$(realpath "$here/../../build/wayguide")"
  else wayguide="$(command -v wayguide || true)"; fi
fi
[ -x "$wayguide" ] || { echo "submit-campaign: no wayguide executable (set WAYGUIDE)" >&2; exit 2; }
# Check the campaign file here, before anything is queued.
if ! check=$("$wayguide" campaign "$campaign" "${args[@]}" --dry-run 2>&1 > /dev/null); then
  echo "$check" >&2
  exit 1
fi

mkdir -p "$out/shards"
export WAYGUIDE="$wayguide" WAYGUIDE_CAMPAIGN="$campaign" WAYGUIDE_OUT="$out" WAYGUIDE_SHARDS="$n"
export WAYGUIDE_ARGS="${args[*]}"
array=$(sbatch --parsable --export=ALL --array="1-$n" --chdir="$out" \
  --output="$out/shards/slurm-%A_%a.out" "${sbatch_opts[@]}" "$here/campaign-shard.sbatch")
array="${array%%;*}"
merge=$(sbatch --parsable --export=ALL --dependency="afterok:$array" --chdir="$out" \
  --output="$out/shards/slurm-merge-%j.out" "${sbatch_opts[@]}" "$here/campaign-merge.sbatch")
merge="${merge%%;*}"
echo "$array $merge"
