#!/usr/bin/env bash
# The same split with GNU parallel: N shards on this machine, or on others over ssh
# (parallel's --sshlogin; OUT must then be on a shared file system), then the merge.
#
#   scripts/slurm/parallel-campaign.sh CAMPAIGN OUT N [wayguide campaign options...] [-- parallel options...]
#
# e.g.  scripts/slurm/parallel-campaign.sh experiments/comparison/campaign.yaml results/comparison 4
#       scripts/slurm/parallel-campaign.sh c.yaml /shared/out 32 -- --sshlogin 8/node1,8/node2
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,9p' "$0" >&2
  exit 2
fi
here="$(cd "$(dirname "$0")" && pwd)"
campaign="$(realpath "$1")"
out="$(realpath -m "$2")"
n="$3"
shift 3
case "$n" in '' | *[!0-9]* | 0) echo "parallel-campaign: N must be a whole number >= 1, got '$n'" >&2; exit 2 ;; esac
args=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do args+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
wayguide="${WAYGUIDE:-}"
if [ -z "$wayguide" ]; then
  if [ -x "$here/../../build/wayguide" ]; then wayguide="$(realpath "$here/../../build/wayguide")"
  else wayguide="$(command -v wayguide || true)"; fi
fi
[ -x "$wayguide" ] || { echo "parallel-campaign: no wayguide executable (set WAYGUIDE)" >&2; exit 2; }
command -v parallel > /dev/null || { echo "parallel-campaign: GNU parallel is not installed (apt-get install parallel)" >&2; exit 2; }
mkdir -p "$out/shards"
# Each job is one shard, one thread; --halt stops at the first failure (rerun: the shards resume).
parallel --will-cite --halt now,fail=1 "$@" \
  "$wayguide" campaign "$campaign" "${args[@]}" --shard {}/"$n" -j 1 --progress never --resume \
  -o "$out/shards/{}-of-$n" ::: $(seq 1 "$n")
dirs=()
for ((k = 1; k <= n; k++)); do dirs+=("$out/shards/$k-of-$n"); done
"$wayguide" campaign merge "${dirs[@]}" -o "$out"
