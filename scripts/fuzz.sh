#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz/) in build-fuzz with clang 14, ASan and UBSan, and runs
# them over their seed corpora tests/fuzz/corpus/<reader>/ (plus tests/data/hostile/ for the ULog
# reader) with the dictionary tests/fuzz/<reader>.dict. Two modes:
#   scripts/fuzz.sh --ci       # deterministic, as CI runs it: replay every corpus file once, then
#                              # each target with a fixed -seed and a bounded -runs, from the
#                              # checked-in corpus only (a fresh work folder each time)
#   scripts/fuzz.sh [SECONDS]  # a random campaign: SECONDS per target (default 600), a random
#                              # seed, the corpus growing in build-fuzz/corpus/<reader>/
# Every input runs under a memory limit (-rss_limit_mb, -malloc_limit_mb: one allocation larger
# than that is a finding, so an allocation bomb is caught before it exhausts the machine) and a
# time limit (-timeout). Fails on any crash, hang, leak, memory bomb, sanitizer report or
# undocumented exception; the input that caused it is left in build-fuzz/findings/<target>/ and
# the log in build-fuzz/logs/<target>.log.
# Environment: WAYGUIDE_FUZZ_BUILD_DIR (default build-fuzz), WAYGUIDE_FUZZ_JOBS (build jobs, 1),
# WAYGUIDE_FUZZ_PARALLEL (targets run at once, default 1),
# WAYGUIDE_FUZZ_TARGETS (space-separated subset, default all), WAYGUIDE_FUZZ_RUNS (executions per
# target in --ci, default 50000), WAYGUIDE_FUZZ_SEED (seed in --ci, default 1),
# WAYGUIDE_FUZZ_RSS_MB (default 1024), WAYGUIDE_FUZZ_MALLOC_MB (default 64),
# WAYGUIDE_FUZZ_TIMEOUT_S (default 25).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=random
seconds=600
case "${1:-}" in
  --ci) mode=ci ;;
  "") ;;
  *[!0-9]*) echo "usage: scripts/fuzz.sh [--ci | SECONDS]" >&2; exit 2 ;;
  *) seconds="$1" ;;
esac
build="${WAYGUIDE_FUZZ_BUILD_DIR:-build-fuzz}"
jobs="${WAYGUIDE_FUZZ_JOBS:-1}"
parallel="${WAYGUIDE_FUZZ_PARALLEL:-1}"
[[ "$parallel" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: WAYGUIDE_FUZZ_PARALLEL must be a positive whole number, not '$parallel'" >&2; exit 2; }
runs="${WAYGUIDE_FUZZ_RUNS:-50000}"
seed="${WAYGUIDE_FUZZ_SEED:-1}"
limits=(-rss_limit_mb="${WAYGUIDE_FUZZ_RSS_MB:-1024}" -malloc_limit_mb="${WAYGUIDE_FUZZ_MALLOC_MB:-64}"
        -timeout="${WAYGUIDE_FUZZ_TIMEOUT_S:-25}")
cxx=clang++-14
command -v "$cxx" >/dev/null || { echo "fuzz.sh: $cxx not found (apt-get install clang-14)" >&2; exit 2; }

# Instrument every library for coverage and the sanitizers; only the harnesses link libFuzzer's
# main. The optional targets are off: their readers are compiled into the harnesses directly.
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DWAYGUIDE_FUZZ=ON -DWAYGUIDE_BUILD_TESTS=OFF -DWAYGUIDE_BUILD_BENCHMARKS=OFF \
  -DWAYGUIDE_WITH_MPC=OFF -DWAYGUIDE_WITH_PLANNERS=OFF -DWAYGUIDE_WITH_ESTIMATORS=OFF \
  -DWAYGUIDE_WITH_PYTHON=OFF >/dev/null
if [[ -n "${WAYGUIDE_FUZZ_TARGETS:-}" ]]; then
  # shellcheck disable=SC2086 # a space-separated list of targets
  cmake --build "$build" --target $WAYGUIDE_FUZZ_TARGETS -j "$jobs"
else
  cmake --build "$build" --target fuzz_all -j "$jobs"
fi

# The seed folders of a reader: its corpus, and for the ULog reader the hostile files that
# broke an earlier reader (regression inputs).
seed_dirs() {
  echo "tests/fuzz/corpus/$1"
  [[ "$1" == ulog ]] && echo "tests/data/hostile"
  return 0
}

targets="${WAYGUIDE_FUZZ_TARGETS:-$(cat "$build/tests/fuzz/targets.txt")}"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# One target: replay and fixed-seed run (--ci) or a timed campaign. Its outcome goes to
# $build/logs/<target>.status ("ok" or "failed"), so that targets can run side by side.
fuzz_one() {
  local t="$1" reader seeds findings log dict common ok files work
  reader="${t#fuzz_}"
  mapfile -t seeds < <(seed_dirs "$reader")
  findings="$build/findings/$t"
  log="$build/logs/$t.log"
  mkdir -p "$findings" "$build/logs"
  dict=()
  [[ -f "tests/fuzz/$reader.dict" ]] && dict=(-dict="tests/fuzz/$reader.dict")
  common=("${limits[@]}" -max_len=65536 -print_final_stats=1 -artifact_prefix="$findings/")
  ok=true
  if [[ "$mode" == ci ]]; then
    # 1. Replay: every checked-in input once (a regression input must stay harmless).
    mapfile -t files < <(find "${seeds[@]}" -type f ! -name README.md | sort)
    echo "fuzz.sh: $t: replaying ${#files[@]} inputs"
    if ! "$build/tests/fuzz/$t" "${common[@]}" "${files[@]}" >"$log" 2>&1; then ok=false; fi
    # 2. Fuzz from the checked-in corpus only, with a fixed seed and number of executions.
    work="$build/ci-corpus/$reader"
    rm -rf "$work"
    mkdir -p "$work"
    if $ok; then
      echo "fuzz.sh: $t: -seed=$seed -runs=$runs"
      if ! "$build/tests/fuzz/$t" "$work" "${seeds[@]}" "${dict[@]}" "${common[@]}" \
           -seed="$seed" -runs="$runs" >>"$log" 2>&1; then ok=false; fi
    fi
  else
    work="$build/corpus/$reader"  # grows while fuzzing; the checked-in seeds stay as they are
    mkdir -p "$work"
    echo "fuzz.sh: $t for ${seconds} s"
    if ! "$build/tests/fuzz/$t" "$work" "${seeds[@]}" "${dict[@]}" "${common[@]}" \
         -max_total_time="$seconds" >"$log" 2>&1; then ok=false; fi
  fi
  if $ok; then
    grep -E '^(stat::number_of_executed_units|stat::new_units_added|stat::peak_rss_mb)' "$log" |
      tail -n 3 | tr '\n' ' ' | sed "s/^/fuzz.sh: $t ok: /"; echo
    echo ok >"$build/logs/$t.status"
  else
    echo "fuzz.sh: $t FAILED; log $log, input(s) in $findings/" >&2
    tail -n 40 "$log" >&2
    echo failed >"$build/logs/$t.status"
  fi
}

# Up to $parallel targets at once: each is one process with its own seed, corpus folder and
# log, so running them side by side changes no target's executions.
mkdir -p "$build/logs"
running=0
for t in $targets; do
  rm -f "$build/logs/$t.status"
  if ((parallel > 1)); then
    if ((running >= parallel)); then wait -n || true; running=$((running - 1)); fi
    fuzz_one "$t" &
    running=$((running + 1))
  else
    fuzz_one "$t"
  fi
done
wait
failed=()
for t in $targets; do
  [[ "$(cat "$build/logs/$t.status" 2>/dev/null)" == ok ]] || failed+=("$t")
done
if ((${#failed[@]})); then
  echo "fuzz.sh: findings in: ${failed[*]}" >&2
  exit 1
fi
if [[ "$mode" == ci ]]; then
  echo "fuzz.sh: every corpus input replayed; every target ran $runs executions (seed $seed) without a finding"
else
  echo "fuzz.sh: all targets ran ${seconds} s without a finding"
fi
