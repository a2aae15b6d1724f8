#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz/) in build-fuzz with clang 14, ASan and UBSan, and runs
# each for SECONDS (default 60) over its seed corpus tests/fuzz/corpus/<reader>/. Fails on any crash,
# hang (> 10 s on one input), leak, sanitizer report or undocumented exception; the input that
# caused it is left in build-fuzz/findings/<target>/ and the log in build-fuzz/logs/<target>.log.
#   scripts/fuzz.sh          # CI: a minute per reader
#   scripts/fuzz.sh 3600     # an hour per reader
# Environment: WAYGUIDE_FUZZ_BUILD_DIR (default build-fuzz), WAYGUIDE_FUZZ_JOBS (build jobs, 1),
# WAYGUIDE_FUZZ_TARGETS (space-separated subset, default all).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
build="${WAYGUIDE_FUZZ_BUILD_DIR:-build-fuzz}"
jobs="${WAYGUIDE_FUZZ_JOBS:-1}"
cxx=clang++-14
command -v "$cxx" >/dev/null || { echo "fuzz.sh: $cxx not found (apt-get install clang-14)" >&2; exit 2; }

# Instrument every library for coverage and the sanitizers; only the harnesses link libFuzzer's
# main. The optional targets are off: their readers are compiled into the harnesses directly.
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DWAYGUIDE_FUZZ=ON -DWAYGUIDE_BUILD_TESTS=OFF -DWAYGUIDE_BUILD_BENCHMARKS=OFF \
  -DWAYGUIDE_WITH_MPC=OFF -DWAYGUIDE_WITH_PLANNERS=OFF -DWAYGUIDE_WITH_ESTIMATORS=OFF >/dev/null
cmake --build "$build" --target fuzz_all -j "$jobs"

targets="${WAYGUIDE_FUZZ_TARGETS:-$(cat "$build/tests/fuzz/targets.txt")}"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
failed=()
for t in $targets; do
  reader="${t#fuzz_}"
  corpus="tests/fuzz/corpus/$reader"
  work="$build/corpus/$reader"      # grows while fuzzing; the checked-in seeds stay as they are
  findings="$build/findings/$t"
  mkdir -p "$work" "$findings" "$build/logs"
  dict=()
  [[ -f "tests/fuzz/$reader.dict" ]] && dict=(-dict="tests/fuzz/$reader.dict")
  echo "fuzz.sh: $t for ${seconds} s"
  if "$build/tests/fuzz/$t" "$work" "$corpus" "${dict[@]}" -max_total_time="$seconds" \
       -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
       -artifact_prefix="$findings/" >"$build/logs/$t.log" 2>&1; then
    grep -E '^(stat::number_of_executed_units|stat::new_units_added)' "$build/logs/$t.log" |
      tr '\n' ' ' | sed "s/^/fuzz.sh: $t ok: /"; echo
  else
    echo "fuzz.sh: $t FAILED; log $build/logs/$t.log, input(s) in $findings/" >&2
    tail -n 40 "$build/logs/$t.log" >&2
    failed+=("$t")
  fi
done
if ((${#failed[@]})); then
  echo "fuzz.sh: findings in: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz.sh: all targets ran ${seconds} s without a finding"
