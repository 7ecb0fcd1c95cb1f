#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer build of the fastest, most relevant part of the
# suite, in its own build folder (no GL):
#   scripts/sanitize.sh          the geometry tests (import, topology, the robustness inputs)
#                                and the bad-input corpus run through an instrumented `linework`
#   scripts/sanitize.sh quick    the geometry tests only (builds lw_geometry and test_geometry)
# Any sanitizer report fails the run (UBSan halts on the first error; leaks count).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-full}
build_dir=${LINEWORK_SANITIZE_BUILD_DIR:-build-sanitize}
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
# As build.sh: hash paths relative to the checkout, so another clone (CI's) hits the cache.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
export CCACHE_NOHASHDIR=true
start=$(date +%s)

# -O1: instrumented code at -O3 takes much longer to compile and barely runs faster under ASan.
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1" \
  -DLINEWORK_SANITIZE=ON -DLINEWORK_GL=OFF -DLINEWORK_PYTHON=OFF -DLINEWORK_TESTS=ON >/dev/null
targets=(test_geometry)
[ "$mode" = quick ] || targets+=(linework test_bad_input)
cmake --build "$build_dir" --target "${targets[@]}" -j"$(nproc)"
built=$(date +%s)

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
# Warnings the importers print for odd files are expected; the binaries' exit codes decide.
status=0
"$build_dir/tests/test_geometry" --gtest_brief=1 || status=1
if [ "$mode" != quick ]; then
  "$build_dir/tests/test_bad_input" --gtest_brief=1 \
    --gtest_filter='Corpus/BadInput.*:Claims/BadInputHugeClaim.*:BadInputLimits.*:Determinism.*' || status=1
fi
done_at=$(date +%s)
echo "sanitize.sh ($mode): build $((built - start)) s, tests $((done_at - built)) s, total $((done_at - start)) s:" \
  "$( ((status == 0)) && echo passed || echo FAILED)"
exit $status
