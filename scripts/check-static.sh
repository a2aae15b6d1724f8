#!/usr/bin/env bash
# Static checks of wayguide's own C++, failing on any finding:
#   1. clang-format 14 --dry-run -Werror with the repo's .clang-format on every tracked C++ file
#      of the project (include/ src/ tests/ bench/ and the optional targets; nothing vendored);
#   2. clang-tidy 14 with the repo's .clang-tidy (warnings are errors) on the .cpp files of src/
#      and of mpc/ planners/ estimators/ src/, using the compile commands of a configured build
#      (default build/, as scripts/setup.sh makes it; WAYGUIDE_BUILD_DIR to change). A target not
#      in that build's compile_commands.json is skipped with a note.
# Options (environment): WAYGUIDE_STATIC_JOBS (tidy processes, default 2),
# WAYGUIDE_TIDY_SCOPE=all|core (core: src/ only, for a quicker run), WAYGUIDE_SKIP_FORMAT=1,
# WAYGUIDE_SKIP_TIDY=1.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${WAYGUIDE_BUILD_DIR:-build}"
jobs="${WAYGUIDE_STATIC_JOBS:-2}"
scope="${WAYGUIDE_TIDY_SCOPE:-all}"
status=0

mapfile -t cxx_files < <(git ls-files -- 'include/*.hpp' 'src/*.cpp' 'src/*.hpp' 'tests/*.cpp' \
  'tests/*.hpp' 'bench/*.cpp' 'bench/*.hpp' 'mpc/*.cpp' 'mpc/*.hpp' 'planners/*.cpp' \
  'planners/*.hpp' 'estimators/*.cpp' 'estimators/*.hpp' 'python/*.cpp')

if [[ "${WAYGUIDE_SKIP_FORMAT:-0}" != 1 ]]; then
  echo "check-static: clang-format on ${#cxx_files[@]} files"
  if ! clang-format-14 --style=file --dry-run -Werror "${cxx_files[@]}"; then
    echo "check-static: formatting differs; fix with: clang-format-14 -i <file>" >&2
    status=1
  fi
fi

if [[ "${WAYGUIDE_SKIP_TIDY:-0}" != 1 ]]; then
  db="$build/compile_commands.json"
  [[ -f "$db" ]] || { echo "check-static: $db missing; run scripts/setup.sh first" >&2; exit 2; }
  dirs=(src)
  [[ "$scope" == core ]] || dirs+=(mpc/src planners/src estimators/src)
  tidy_files=()
  for d in "${dirs[@]}"; do
    for f in $(git ls-files -- "$d/*.cpp"); do
      if grep -q "\"file\": \"$PWD/$f\"" "$db"; then
        tidy_files+=("$f")
      else
        echo "check-static: $f is not in $db, not tidied"
      fi
    done
  done
  echo "check-static: clang-tidy on ${#tidy_files[@]} files with $jobs processes"
  log="$(mktemp)"
  # xargs runs the files in parallel; clang-tidy exits non-zero on a warning (WarningsAsErrors).
  if ! printf '%s\n' "${tidy_files[@]}" |
      xargs -P "$jobs" -n 1 clang-tidy-14 -p "$build" --quiet >"$log" 2>&1; then
    grep -E "(warning|error):" "$log" | sort -u >&2 || cat "$log" >&2
    echo "check-static: clang-tidy found the above (log $log)" >&2
    status=1
  else
    rm -f "$log"
  fi
fi
[[ $status == 0 ]] && echo "check-static: clean"
exit $status
