#!/usr/bin/env bash
# Installs everything Linework builds, tests and renders with, from Debian 12 packages only.
# Safe to run again: apt skips what is already there.
set -euo pipefail
packages=(
  build-essential cmake ninja-build ccache pkg-config git
  file  # cpack -G DEB (CPACK_DEBIAN_PACKAGE_SHLIBDEPS) needs the file utility: not in a bare Debian
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libembree-dev libtbb-dev
  libopenimageio-dev openimageio-tools libopenexr-dev
  libglm-dev libeigen3-dev
  libassimp-dev
  libcairo2-dev libpng-dev zlib1g-dev  # PNG is written and read natively (shading/png_io.cpp)
  libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopengl-dev  # opengl.pc, which shading/gl/CMakeLists.txt asks pkg-config for (not in a bare Debian)
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libgbm1 libepoxy-dev libglfw3-dev xvfb xauth
  librsvg2-bin poppler-utils
  help2man python3-jsonschema  # man pages from --help at build time; the scene schema's test
  blender  # the add-on's headless test (blender/linework_addon.py): 55 MB to fetch, 3 s to start
  pybind11-dev python3-dev python3-numpy  # the Python module (python/) and its tests
  clang libclang-rt-14-dev libcgal-demo assimp-testmodels  # fuzzing (libFuzzer); real meshes for the corpus test
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
