#!/usr/bin/env bash
# Joins the shards of a campaign once every task of the array has finished (submit-campaign.sh
# submits it with --dependency=afterok:ARRAY_JOB): WAYGUIDE_OUT/runs.csv, byte-identical to a
# single machine's. Environment as campaign-shard.sbatch.
#SBATCH --job-name=wayguide-merge
#SBATCH --ntasks=1
set -euo pipefail
n="${WAYGUIDE_SHARDS:?}"
dirs=()
for ((k = 1; k <= n; k++)); do dirs+=("${WAYGUIDE_OUT:?}/shards/$k-of-$n"); done
exec "${WAYGUIDE:?}" campaign merge "${dirs[@]}" -o "$WAYGUIDE_OUT"
