#!/usr/bin/env bash
# Installs the build into a fresh prefix, then checks what a user of the installed tree relies on:
# find_package(wayguide) and wayguide::core/io in a project outside the tree, `wayguide --version`,
# and the installed binary finding its plotting scripts under share/wayguide (not the source tree).
# Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"
src="$2"
work="$(mktemp -d "${TMPDIR:-/tmp}/wayguide-install-XXXXXX")"
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/lib/cmake/wayguide/wayguideConfig.cmake"
test -f "$work/prefix/include/wayguide/version.hpp"
test -f "$work/prefix/share/wayguide/tools/plot_run.py"
test -f "$work/prefix/share/bash-completion/completions/wayguide"
if command -v help2man > /dev/null; then test -f "$work/prefix/share/man/man1/wayguide.1"; fi

generator=()
command -v ninja > /dev/null && generator=(-G Ninja)
cmake -S "$src/tests/install/consumer" -B "$work/consumer" "${generator[@]}" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/consumer.log"
cmake --build "$work/consumer" > "$work/consumer-build.log"
out="$("$work/consumer/consumer")"
echo "$out"
[[ "$out" == "wayguide "*": completed, 5/5 waypoints" ]]

version="$("$work/prefix/bin/wayguide" --version)"
echo "$version"
[[ "$version" == "wayguide "[0-9]*.[0-9]*.[0-9]*" ("*")" ]]

# The installed binary runs the installed plotting script, not the source tree's: a marker line
# put at the top of the installed copy must run.
if [ -x /usr/bin/python3 ] && /usr/bin/python3 -c "import matplotlib" 2> /dev/null; then
  sed -i '1a import pathlib, sys; pathlib.Path(sys.argv[1], "installed-script-ran").touch()' \
    "$work/prefix/share/wayguide/tools/plot_run.py"
  "$work/prefix/bin/wayguide" run --guidance unsupervised --out "$work/run" > /dev/null 2> "$work/run.log"
  test -f "$work/run/figures/fig4_paths.png"
  test -f "$work/run/installed-script-ran"
fi
echo "install test: ok"
