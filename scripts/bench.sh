#!/usr/bin/env bash
# Benchmark: whole `linework render` processes (median of runs, wall time, peak memory) and
# each stage, on generated blobs of 10k, 100k and 1M triangles (OBJ and binary PLY) and on the
# real meshes in ../shared/meshes when they are there, and the 1M blob at 512^2 to 4096^2 pixels
# (time against pixels). Usage: scripts/bench.sh [RUNS] [JSON]
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
json=${2:-build/bench.json}
scripts/build.sh >/dev/null
meshes=()
for m in ../shared/meshes/teapot_classic.obj ../shared/meshes/spot_triangulated.obj ../shared/meshes/rocker-arm.obj; do
  [ -f "$m" ] && meshes+=(--mesh "$m")
done
echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
build/apps/linework bench --runs "$runs" --work-dir build/bench-meshes --json "$json" --pixel-sweep 512 1024 2048 4096 "${meshes[@]}"
