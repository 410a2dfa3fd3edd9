#!/usr/bin/env bash
# ASan + UBSan and libFuzzer run of microcomp's input side.
#   run_sanitized.sh SOURCE_DIR WORK_DIR [FUZZ_SECONDS]
# 1. Configures WORK_DIR/build with clang, -fsanitize=address,undefined (every
#    report fatal) and libFuzzer instrumentation; builds the fuzz targets and
#    the fast unit tests of core, physics, meshes, lumped and the input readers.
# 2. Runs those tests: any sanitizer report fails the run.
# 3. Replays every kept finding (tests/fuzz/regressions/<target>/), then fuzzes
#    each reader for FUZZ_SECONDS (default 30) from a corpus seeded with the
#    device files and tables of validation/ and tests/fuzz/unit_seeds.txt.
#    A crash, leak, timeout (10 s) or memory blow-up (2 GB) fails the run; the
#    input is left in WORK_DIR/findings/<target>/ to add as a regression.
set -euo pipefail
src=$(cd "$1" && pwd)
work=$2
seconds=${3:-30}
mkdir -p "$work"
work=$(cd "$work" && pwd)
build=$work/build
jobs=$(nproc 2>/dev/null || echo 2)

for tool in clang++; do
  command -v "$tool" >/dev/null || { echo "sanitize: $tool not found (setup.sh installs clang)" >&2; exit 1; }
done

cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DMICROCOMP_SANITIZE=ON -DMICROCOMP_FUZZ=ON -DMICROCOMP_PYTHON=OFF \
  -DMICROCOMP_BUILD_BENCHMARKS=OFF -DMICROCOMP_TEST_MODULES="core;physics;meshes;lumped;pipeline" \
  >"$work/configure.log" 2>&1 || { cat "$work/configure.log" >&2; exit 1; }

tests=(test_core_format test_physics_radial_gap
       test_meshes_radial_mesh test_meshes_triangle_mesh test_meshes_triangle_kernel
       test_meshes_planform test_meshes_planform_polygon_valve
       test_lumped_theory test_lumped_valve test_lumped_input test_lumped_compressor
       test_lumped_multistage test_lumped_dynamic_diaphragm test_lumped_performance_search
       test_pipeline_units test_pipeline_device)
fuzzers=(fuzz_units fuzz_csv fuzz_device)
start=$(date +%s)
cmake --build "$build" -j "$jobs" --target "${tests[@]}" "${fuzzers[@]}" >"$work/build.log" 2>&1 ||
  { tail -50 "$work/build.log" >&2; exit 1; }
echo "sanitize: built ${#tests[@]} test programs and ${#fuzzers[@]} fuzz targets in $(( $(date +%s) - start )) s"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
start=$(date +%s)
cases=0
for t in "${tests[@]}"; do
  exe=$(find "$build/tests" -name "$t" -type f -perm -u+x | head -1)
  n=$("$exe" --gtest_list_tests | grep -c '^  ')
  "$exe" --gtest_brief=1 >"$work/$t.log" 2>&1 || { echo "sanitize: $t failed under ASan/UBSan:" >&2; tail -40 "$work/$t.log" >&2; exit 1; }
  cases=$((cases + n))
done
echo "sanitize: $cases test cases in ${#tests[@]} programs clean under ASan + UBSan in $(( $(date +%s) - start )) s"

seed_corpus() {  # target -> seed folder
  local dir=$work/seeds/$1
  rm -rf "$dir" && mkdir -p "$dir"
  case $1 in
    fuzz_units) local i=0
      while IFS= read -r line; do i=$((i + 1)); printf '%s' "$line" >"$dir/seed$i"; done \
        <"$src/tests/fuzz/unit_seeds.txt" ;;
    fuzz_csv) cp "$src"/validation/data/*.csv "$src"/validation/examples/fit/*.csv "$dir"/ 2>/dev/null || true ;;
    fuzz_device) cp "$src"/validation/devices/*.yaml "$dir"/ ;;
  esac
  echo "$dir"
}

for f in "${fuzzers[@]}"; do
  exe=$build/tests/fuzz/$f
  regressions=$src/tests/fuzz/regressions/$f
  if [ -d "$regressions" ] && [ -n "$(ls -A "$regressions")" ]; then
    "$exe" "$regressions"/* >"$work/$f.regressions.log" 2>&1 ||
      { echo "sanitize: $f fails on a kept regression input:" >&2; tail -40 "$work/$f.regressions.log" >&2; exit 1; }
  fi
  seeds=$(seed_corpus "$f")
  corpus=$work/corpus/$f && mkdir -p "$corpus"
  findings=$work/findings/$f && rm -rf "$findings" && mkdir -p "$findings"
  "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
    -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" "$seeds" >"$work/$f.log" 2>&1 ||
    { echo "sanitize: $f found a failing input (kept in $findings):" >&2; tail -60 "$work/$f.log" >&2; exit 1; }
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/$f.log" | grep -o '[0-9]*$')
  echo "sanitize: $f ran $execs inputs in $seconds s, no crash, leak or hang"
done
