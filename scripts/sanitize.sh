#!/usr/bin/env bash
# The sanitizer builds (docs/RUNS.md, "Sanitizers"):
#   scripts/sanitize.sh           AddressSanitizer + UndefinedBehaviorSanitizer (clang): build-asan/,
#                                 then the unit and app tiers under them
#   scripts/sanitize.sh thread    ThreadSanitizer: build-tsan/, then one fluid, one DEM and one
#                                 coupled case through the binary on 2 threads
# Any report fails the run (halt_on_error). Needs the dependencies of scripts/build.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-address}
if [ "$mode" = thread ]; then
  dir=build-tsan
  cmake -S . -B $dir -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHFDIB_SANITIZE=thread \
    -DHFDIB_BUILD_BENCHMARKS=OFF -DHFDIB_BUILD_TESTS=OFF > /dev/null
  cmake --build $dir -j2 --target hfdib
  export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/cmake/tsan.supp"
  bin=$dir/apps/hfdib/hfdib out=$dir/tsan_out
  rm -rf $out
  $bin run tests/app/cases/tiny_cavity.toml -o $out/fluid --threads 2 --set time.max_steps=10
  $bin run tests/app/cases/dem_drop.toml -o $out/dem --threads 2 --set time.max_steps=300
  $bin run tests/app/cases/coupled_tiny.toml -o $out/coupled --threads 2
  echo "ThreadSanitizer: no report on the fluid, DEM and coupled cases"
else
  # One clang build serves this and scripts/fuzz.sh (HFDIB_BUILD_FUZZERS instruments everything
  # with address,undefined and coverage, and adds the fuzz targets).
  dir=build-asan
  ./scripts/configure_asan.sh $dir
  cmake --build $dir -j2
  export ASAN_OPTIONS="halt_on_error=1 detect_leaks=1 abort_on_error=1"
  export UBSAN_OPTIONS="halt_on_error=1 print_stacktrace=1"
  export LSAN_OPTIONS="suppressions=$PWD/cmake/lsan.supp print_suppressions=0"
  ctest --test-dir $dir -L "unit|app" -j2 --output-on-failure
  echo "AddressSanitizer + UndefinedBehaviorSanitizer: unit and app tiers clean"
fi
