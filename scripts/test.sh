#!/usr/bin/env bash
# Set up and build (as run-paper.sh does), then run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --test-dir "${WAYGUIDE_BUILD_DIR:-build}" --output-on-failure -j "${WAYGUIDE_JOBS:-2}"
