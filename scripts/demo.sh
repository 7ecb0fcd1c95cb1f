#!/usr/bin/env bash
# Installs what is needed, builds, and renders the demo scene (data/demo) in every style into
# a folder (default out/): PNGs with exact lines, the lines alone as layered SVG, a PDF, and a
# contact sheet of them all. Each step is a plain `linework` command you can copy.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=${1:-out}
mkdir -p "$out"
linework=${LINEWORK_BUILD_DIR:-build}/apps/linework
# The scene file holds every render of the demo as one job each: the four styles, one with
# per-object looks (toon, but the ball Gooch, the nut hatched, the rod blue), the lines alone
# (SVG and PNG), and an A4 PDF. One of them as a plain command, for comparison:
#   linework render data/demo/demo.obj --azimuth 20 --elevation 28 --size 1600x1000 --style toon -o demo-toon.png
"$linework" render --scene data/demo/demo.json --output-dir "$out"
"$linework" montage "$out"/demo-{toon,gooch,hatch,pixel,mixed,lines}.png --columns 3 --cell-width 640 \
  -o "$out/contact-sheet.png"
echo "demo written to $out/: $(cd "$out" && ls | tr '\n' ' ')"
