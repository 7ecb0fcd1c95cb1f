#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, AddressSanitizer + UndefinedBehaviorSanitizer) in their
# own build folder and runs each for a set time:
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]     (default 60 s; all targets)
# Targets: fuzz_obj fuzz_ply fuzz_stl fuzz_off fuzz_gltf (one reader each, through load_mesh),
# fuzz_topology (load, build_topology, extract_feature_lines) and fuzz_scene (scene files). Seeds come from
# fuzz/corpus/<target>/ (kept small, in git); what the fuzzer adds grows in the build folder.
# A crash, sanitizer report, leak, time-out or memory blow-up is saved as
# <build>/fuzz-artifacts/<target>/crash-* (or leak-, timeout-, oom-); reproduce it with
#   <build>/fuzz/<target> FILE
# and add it as a regression test (tests/geometry/test_robust_fuzz_regressions.cpp).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift $(( $# > 0 ? 1 : 0 ))
targets=("$@")
((${#targets[@]})) || targets=(fuzz_obj fuzz_ply fuzz_stl fuzz_off fuzz_gltf fuzz_topology fuzz_scene)
build_dir=${LINEWORK_FUZZ_BUILD_DIR:-build-fuzz}
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}

command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found; run scripts/install-deps.sh" >&2; exit 2; }
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-fno-sanitize-recover=undefined" \
  -DLINEWORK_FUZZ=ON -DLINEWORK_SANITIZE=ON -DLINEWORK_GL=OFF -DLINEWORK_PYTHON=OFF -DLINEWORK_TESTS=OFF >/dev/null
cmake --build "$build_dir" --target "${targets[@]}" -j"$(nproc)"

# Leaks are reported as failures too; the limits make an allocation the input does not justify
# a finding instead of a swapping machine.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
failed=0
for target in "${targets[@]}"; do
  seeds=fuzz/corpus/$target
  work=$build_dir/fuzz-corpus/$target
  artifacts=$build_dir/fuzz-artifacts/$target
  log=$build_dir/fuzz-logs/$target.log
  mkdir -p "$work" "$artifacts" "$(dirname "$log")"
  dict=()
  case $target in
    fuzz_obj) dict=(-dict=fuzz/obj.dict) ;;
    fuzz_ply) dict=(-dict=fuzz/ply.dict) ;;
    fuzz_stl) dict=(-dict=fuzz/stl.dict) ;;
    fuzz_off) dict=(-dict=fuzz/off.dict) ;;
  esac
  status=0
  "$build_dir/fuzz/$target" "$work" "$seeds" "${dict[@]}" -max_total_time="$seconds" -max_len=65536 \
    -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" >"$log" 2>&1 || status=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$log" | tail -1 || echo "cov: ?")
  corpus=$(find "$work" -type f | wc -l)
  if ((status == 0)); then
    echo "$target: ok, $runs runs in ${seconds} s, $cov, corpus $corpus inputs"
  else
    failed=1
    echo "$target: FOUND A PROBLEM (exit $status) after $runs runs; see $log and $artifacts/"
    grep -m5 -E 'ERROR: |runtime error|fuzz invariant|SUMMARY' "$log" | sed 's/^/  /' || true
  fi
done
exit $failed
