#!/usr/bin/env bash
# Installs what is needed, builds, and runs the whole test suite (this is what CI runs).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh "$@"
build_dir=${LINEWORK_BUILD_DIR:-build}
# The GL preview tests open a real window: give them a virtual X display.
cd "$build_dir"
if command -v xvfb-run >/dev/null 2>&1; then
  xvfb-run -a -s "-screen 0 1280x1024x24" ctest -j"$(nproc)" --output-on-failure --timeout 600
else
  ctest -j"$(nproc)" --output-on-failure --timeout 600
fi
