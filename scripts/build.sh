#!/usr/bin/env bash
# Configures and builds Linework into build/ (Release, Ninja, ccache). Extra arguments go to
# CMake, e.g. scripts/build.sh -DLINEWORK_GL=OFF.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${LINEWORK_BUILD_DIR:-build}
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
# Paths inside the checkout are hashed relative to it, so another clone (CI's) reuses the cache.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
export CCACHE_NOHASHDIR=true
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
