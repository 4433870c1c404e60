#!/usr/bin/env bash
# libFuzzer over the readers of untrusted files (docs/RUNS.md, "Fuzzing"): the case parser, the
# CT readers (TIFF, .mhd + raw, .nhdr), the mesh importer (STL, OBJ), the .vdb reader and the
# checkpoint reader, built with clang, AddressSanitizer and UndefinedBehaviorSanitizer.
#   scripts/fuzz.sh SECONDS [TARGET ...]   fuzz each target SECONDS (default 600), two at a time,
#                                          growing tests/fuzz/corpus/TARGET; crashes in build-asan/crashes/
#   scripts/fuzz.sh replay                 run every target once over its committed corpus (CI)
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(case ct mesh vdb checkpoint)
dir=build-asan  # shared with scripts/sanitize.sh
./scripts/configure_asan.sh $dir
cmake --build $dir -j2 $(printf -- '--target fuzz_%s ' "${targets[@]}")
# Third-party caches (OpenVDB, HDF5) live to the exit; an impossible allocation size becomes
# std::bad_alloc, which the readers turn into InputError.
export ASAN_OPTIONS="detect_leaks=0 allocator_may_return_null=1"
corpus=tests/fuzz/corpus
if [ "$what" = replay ]; then
  for t in "${targets[@]}"; do
    $dir/fuzz/fuzz_$t -runs=0 $corpus/$t
  done
  echo "fuzz replay: every corpus input handled cleanly"
  exit 0
fi
mkdir -p $dir/crashes
run() {
  local t=$1
  mkdir -p $corpus/$t
  (cd $dir/crashes && ../fuzz/fuzz_$t -max_total_time="$what" -timeout=20 -rss_limit_mb=4096 \
    -max_len=262144 -print_final_stats=1 ../../$corpus/$t > fuzz_$t.log 2>&1) || true
  echo "fuzz_$t: $(grep -E 'stat::number_of_executed_units' $dir/crashes/fuzz_$t.log | tail -1)," \
    "crashes: $(ls $dir/crashes | grep -c -E '^(crash|leak|timeout|oom)-' || true)"
}
i=0
for t in "${targets[@]}"; do
  run "$t" &
  i=$((i + 1))
  if [ $((i % 2)) -eq 0 ]; then wait; fi
done
wait
