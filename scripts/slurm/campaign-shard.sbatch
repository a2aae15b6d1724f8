#!/usr/bin/env bash
# One shard of a campaign, as one task of a SLURM job array: the array index is the shard.
# Submitted by submit-campaign.sh, which sets (through --export):
#   WAYGUIDE          the wayguide executable
#   WAYGUIDE_CAMPAIGN the campaign file
#   WAYGUIDE_OUT      the output folder; this task writes WAYGUIDE_OUT/shards/K-of-N
#   WAYGUIDE_SHARDS   N, the number of shards (the array is 1-N)
#   WAYGUIDE_ARGS     further options of `wayguide campaign` (e.g. --quick), may be empty
# A task that is requeued or resubmitted resumes its shard (--resume).
#SBATCH --job-name=wayguide-shard
#SBATCH --ntasks=1
set -euo pipefail
k="${SLURM_ARRAY_TASK_ID:?not a task of a job array}"
n="${WAYGUIDE_SHARDS:?}"
# shellcheck disable=SC2086  # WAYGUIDE_ARGS is a list of options
exec "${WAYGUIDE:?}" campaign "${WAYGUIDE_CAMPAIGN:?}" ${WAYGUIDE_ARGS:-} --shard "$k/$n" \
  -j "${SLURM_CPUS_PER_TASK:-1}" --progress never --resume -o "${WAYGUIDE_OUT:?}/shards/$k-of-$n"
