#!/usr/bin/env bash
# Installs what is needed, builds, and runs the whole test suite (this is what CI runs).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh "$@"
build_dir=${LINEWORK_BUILD_DIR:-build}
# The GL preview tests open a real window: give them a virtual X display.
(
  cd "$build_dir"
  if command -v xvfb-run >/dev/null 2>&1; then
    xvfb-run -a -s "-screen 0 1280x1024x24" ctest -j"$(nproc)" --output-on-failure --timeout 600
  else
    ctest -j"$(nproc)" --output-on-failure --timeout 600
  fi
)
# Then the geometry tests and the bad-input corpus again, built with AddressSanitizer and
# UndefinedBehaviorSanitizer (its own build folder; about 6 minutes cold, 1-2 with ccache).
# LINEWORK_SKIP_SANITIZE=1 skips it for a quick local run.
if [ "${LINEWORK_SKIP_SANITIZE:-0}" != 1 ]; then
  scripts/sanitize.sh full
fi
