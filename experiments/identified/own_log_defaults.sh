#!/usr/bin/env bash
# `wayguide identify LOG` with no option on the paper mission's own noisy log, over seeds: fly
# the mission (noise as in docs/identification.md), identify its timeseries.csv with the
# defaults, fly again on that model with kappa(0) from rho, and print one line per seed: the
# second flight's exit status (0: every waypoint), the structure chosen, rho, each of the x, y, z
# stiffness and damping with its standard error ("!" where the 95 % interval misses the nominal
# 3 and 4.5), and how many intervals hold it.
# Usage: experiments/identified/own_log_defaults.sh [SEEDS (default 10)] [FREQUENCY_FACTOR (1)]
# Writes results/own_log_defaults/; needs build/wayguide and /usr/bin/python3 with yaml.
set -euo pipefail
cd "$(dirname "$0")/../.."
seeds="${1:-10}"
factor="${2:-1}"
wayguide="$PWD/build/wayguide"
out="$PWD/results/own_log_defaults"
one() {
  local s=$1 d="$out/seed${1}_x$factor"
  mkdir -p "$d" && cd "$d"
  local w1 w2
  w1=$(/usr/bin/python3 -c "print(1 * $factor)")
  w2=$(/usr/bin/python3 -c "print(2 * $factor)")
  local body
  body="waypoints:
  list:
    - [0, 0, 1, pi/6]
    - [0, 1, 1, pi/6]
    - [1, 1, 1, pi/6]
    - [1, 0, 1, pi/6]
    - [1, 0, 0, pi/6]
disturbances:
  - type: sinusoid
    force: {amplitude: [0.2, 0.2, 0.2], angular_frequency: [$w1, $w1, $w1], phase: [0, 0, 0]}
    torque: {amplitude: [0.01, 0.01, 0.01], angular_frequency: [$w2, $w2, $w2], phase: [0, 0, 0]}
measurement: {position_noise: 0.01, velocity_noise: 0.02, heading_noise: 0.01, heading_rate_noise: 0.02}"
  printf 'name: noisy\nseed: %s\n%s\nguidance:\n  laws: [agsmc]\n' "$s" "$body" > noisy.yaml
  printf 'name: identified\nseed: %s\nguidance_model: {from_file: ident/model.yaml}\n%s\nguidance:\n  laws: [agsmc]\n  agsmc: {kappa0_from_rho: {margin: 1.0}}\n' \
    "$((1000 + s))" "$body" > identified.yaml
  "$wayguide" run noisy.yaml --out run --no-plots -q > /dev/null
  if ! "$wayguide" identify run/agsmc/timeseries.csv --out ident --no-plots -q -j 1 2> identify.err; then
    echo "seed $s: identify failed: $(tail -1 identify.err)"
    return
  fi
  local rc=0
  "$wayguide" run identified.yaml --out run2 --no-plots -q > /dev/null 2> run2.err || rc=$?
  /usr/bin/python3 - "$s" "$rc" <<'PY'
import sys, yaml
seed, rc = sys.argv[1], sys.argv[2]
m = yaml.safe_load(open("ident/model.yaml"))
out = [f"seed {seed} rc {rc} structure {m.get('structure')} rho {m.get('rho'):.3f}"]
inside = total = 0
for c in ("x", "y", "z"):
    ch = m["channels"][c]
    if "stiffness" not in ch:
        out.append(f"{c}: not identified")
        continue
    for key, truth in (("stiffness", 3.0), ("damping", 4.5)):
        v, se = ch[key], ch[key + "_std"]
        hit = abs(v - truth) <= 1.96 * se
        inside += hit
        total += 1
        out.append(f"{c}.{key[0]} {v:.2f}±{se:.2f}{'' if hit else '!'}")
out.append(f"inside {inside}/{total}")
print(" ".join(out))
PY
}
mkdir -p "$out"
for s in $(seq 1 "$seeds"); do (one "$s"); done
