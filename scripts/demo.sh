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
scene=data/demo/demo.obj
view=(--azimuth 20 --elevation 28 --size 1600x1000)
for style in toon gooch hatch pixel; do
  "$linework" render "$scene" "${view[@]}" --style "$style" -o "$out/demo-$style.png"
done
"$linework" render "$scene" "${view[@]}" --style none --hidden -o "$out/demo-lines.svg" -o "$out/demo-lines.png"
"$linework" render "$scene" "${view[@]}" --style toon --page A4 --orientation landscape --dpi 150 --margin 10 \
  -o "$out/demo-a4.pdf"
"$linework" montage "$out"/demo-{toon,gooch,hatch,pixel,lines}.png --columns 3 --cell-width 640 \
  -o "$out/contact-sheet.png"
echo "demo written to $out/: $(cd "$out" && ls | tr '\n' ' ')"
