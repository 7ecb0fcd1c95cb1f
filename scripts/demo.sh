#!/usr/bin/env bash
# Installs what is needed, builds, and renders the demo scene in every style into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=${1:-out}
mkdir -p "$out"
bin=${LINEWORK_BUILD_DIR:-build}/apps/linework
"$bin" demo --output-dir "$out"
echo "demo written to $out/"
