#!/usr/bin/env bash
# A real scheduler: starts a single-node SLURM cluster on localhost from Debian's slurm-wlm and
# munge (munged, slurmctld and slurmd, a generated slurm.conf in a temporary folder, free ports),
# submits the quick comparison campaign as a job array of two shards and the dependent merge job
# (scripts/slurm/submit-campaign.sh), waits (bounded), and compares the merged runs.csv with the
# one a single machine writes. Every daemon it started is stopped on the way out, whatever
# happens.
#
#   tests/slurm/slurm_campaign_test.sh WAYGUIDE_BINARY REPO_DIR
#
# Exit status 77 (ctest's "skipped", with the reason on stdout) where SLURM cannot start: not
# root, a package missing, or a daemon that does not come up.
set -uo pipefail
wayguide="$1"
repo="$2"
skip() { echo "SKIPPED: $*"; exit 77; }
fail() { echo "FAILED: $*"; exit 1; }

[ "$(id -u)" -eq 0 ] || skip "the SLURM daemons run as root here (not root: uid $(id -u))"
for c in munged munge slurmctld slurmd sbatch squeue sinfo scancel python3; do
  command -v "$c" > /dev/null ||
    skip "'$c' is missing (apt-get install slurm-wlm munge; scripts/setup.sh lists them)"
done

# Nothing of a surrounding SLURM job or cluster leaks in.
for v in $(compgen -e | grep '^SLURM_' || true); do unset "$v"; done
tmp="$(mktemp -d /tmp/wayguide-slurm.XXXXXX)"
chmod 755 "$tmp"  # munged wants its socket's folders searchable by all
pids=()

dump_logs() {
  for f in "$tmp"/*.log "$tmp"/out/shards/*.out; do
    [ -f "$f" ] && { echo "--- $f (end)"; tail -n 15 "$f"; }
  done
}
cleanup() {
  if [ -f "$tmp/slurm.conf" ] && [ ${#pids[@]} -gt 1 ]; then
    SLURM_CONF="$tmp/slurm.conf" scancel --full --quiet --user=root 2> /dev/null
    for _ in $(seq 20); do
      [ -z "$(SLURM_CONF="$tmp/slurm.conf" squeue -h 2> /dev/null)" ] && break
      sleep 0.5
    done
  fi
  # Last started, first stopped: slurmd, slurmctld, munged.
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2> /dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 20); do kill -0 "$p" 2> /dev/null || break; sleep 0.25; done
    kill -KILL "$p" 2> /dev/null
    wait "$p" 2> /dev/null
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# ---- munge ----
mkdir -m 755 "$tmp/munge"
head -c 1024 /dev/urandom > "$tmp/munge/munge.key"
chmod 400 "$tmp/munge/munge.key"
socket="$tmp/munge/munge.sock"
munged -F --key-file="$tmp/munge/munge.key" --socket="$socket" --pid-file="$tmp/munge/munged.pid" \
  --seed-file="$tmp/munge/munged.seed" --log-file="$tmp/munged.log" > "$tmp/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 40); do [ -S "$socket" ] && break; sleep 0.25; done
munge -S "$socket" -n 2> /dev/null | unmunge -S "$socket" > /dev/null 2>&1 ||
  { dump_logs; skip "munged did not start (its log above)"; }

# ---- slurm ----
host="$(hostname -s)"
mkdir -p "$tmp/state" "$tmp/spool"
ctld_port="$(free_port)"
slurmd_port="$(free_port)"
[ "$ctld_port" = "$slurmd_port" ] && slurmd_port="$(free_port)"
cat > "$tmp/slurm.conf" << CONF
ClusterName=wayguidetest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmdParameters=config_overrides
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=wayguidetest Nodes=$host Default=YES MaxTime=10 State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -D -i -f "$SLURM_CONF" > "$tmp/slurmctld.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > "$tmp/slurmd.log" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 60); do
  state="$(sinfo -h -n "$host" -o %T 2> /dev/null || true)"
  [ "$state" = "idle" ] && break
  sleep 0.5
done
[ "$state" = "idle" ] || { dump_logs; skip "the SLURM node did not come up (state '$state'; logs above)"; }
echo "SLURM up: slurmctld :$ctld_port, slurmd :$slurmd_port, node $host idle"

# ---- the campaign, on one machine and on the cluster ----
campaign="$repo/experiments/comparison/campaign.yaml"
"$wayguide" campaign "$campaign" --quick -j 2 --parallel threads --progress never \
  -o "$tmp/single" 2> "$tmp/single.log" || { cat "$tmp/single.log"; fail "the single-machine run"; }

ids="$(WAYGUIDE="$wayguide" "$repo/scripts/slurm/submit-campaign.sh" "$campaign" "$tmp/out" 2 \
  --quick 2> "$tmp/submit.log")" || { cat "$tmp/submit.log"; dump_logs; fail "sbatch"; }
read -r array merge <<< "$ids"
echo "submitted: array job $array (2 shards), merge job $merge"
deadline=$((SECONDS + 150))
while [ -n "$(squeue -h 2> /dev/null)" ]; do
  [ $SECONDS -lt $deadline ] || { squeue; dump_logs; fail "the jobs did not finish in 150 s"; }
  sleep 1
done

[ -f "$tmp/out/runs.csv" ] || { dump_logs; fail "no merged runs.csv (the jobs' output above)"; }
rows=$(($(wc -l < "$tmp/single/runs.csv") - 1))
cmp "$tmp/single/runs.csv" "$tmp/out/runs.csv" ||
  { diff "$tmp/single/runs.csv" "$tmp/out/runs.csv" | head -20; fail "runs.csv differs"; }
for t in "$tmp"/single/trajectories/*.csv; do
  cmp "$t" "$tmp/out/trajectories/$(basename "$t")" || fail "trajectory $(basename "$t") differs"
done
echo "PASSED: the SLURM array's 2 shards, merged, give the single machine's runs.csv ($rows runs) byte for byte"
