#!/usr/bin/env bash
# Builds the libFuzzer targets of test/fuzz (clang, ASan + UBSan, the
# option SKIDVIO_FUZZ) in build-fuzz/ and runs each for a set time over its
# seed corpus, one after the other (test/fuzz/README.md):
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]
#
# SECONDS_PER_TARGET defaults to 600; TARGET names are those of
# test/fuzz/<name>_fuzzer.cpp (default: all). New inputs go to
# build-fuzz/fuzz/corpus/<name>/, findings to build-fuzz/fuzz/artifacts/<name>/
# (a crash, an abort, a sanitizer report or an escaped exception: crash-*;
# an input slower than SKIDVIO_FUZZ_TIMEOUT s, default 10: timeout-*; over
# 2 GB: oom-*). Prints per target executions, exec/s, time, crashes, hangs;
# exits 1 when any target found something.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
build=${SKIDVIO_FUZZ_BUILD:-build-fuzz}
timeout_s=${SKIDVIO_FUZZ_TIMEOUT:-10}

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in test/fuzz/*_fuzzer.cpp; do
    n=$(basename "$f")
    targets+=("${n%_fuzzer.cpp}")
  done
fi

if [ ! -f "$build/CMakeCache.txt" ]; then
  launcher=()
  if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DSKIDVIO_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSKIDVIO_BUILD_TESTS=OFF -DSKIDVIO_BUILD_BENCHMARKS=OFF -DSKIDVIO_WITH_ROS=OFF "${launcher[@]}"
fi
# Targets whose libraries are not built here (the bag ones without ROS1) are skipped.
available=$(cmake --build "$build" --target help | sed -n 's/^\.\.\. fuzz_//p')
runnable=()
for t in "${targets[@]}"; do
  if grep -qx "$t" <<< "$available"; then runnable+=("$t"); else echo "fuzz: no target fuzz_$t in $build, skipped"; fi
done
[ ${#runnable[@]} -gt 0 ] || { echo "fuzz: nothing to run"; exit 2; }
cmake --build "$build" -j "${SKIDVIO_JOBS:-2}" --target "${runnable[@]/#/fuzz_}"

rows=()
found=0
for t in "${runnable[@]}"; do
  work="$build/fuzz/corpus/$t"
  artifacts="$build/fuzz/artifacts/$t"
  log="$build/fuzz/$t.log"
  mkdir -p "$work" "$artifacts"
  echo "fuzz: $t for ${seconds} s (log $log)"
  start=$(date +%s)
  # The first folder collects new inputs; the committed seeds are only read.
  nice -n 10 "$build/bin/fuzz_$t" "$work" "test/fuzz/corpus/$t" -max_total_time="$seconds" -timeout="$timeout_s" \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" > "$log" 2>&1 || true
  elapsed=$(( $(date +%s) - start ))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  crashes=$(find "$artifacts" -newermt "@$start" \( -name 'crash-*' -o -name 'oom-*' -o -name 'leak-*' \) | wc -l)
  hangs=$(find "$artifacts" -newermt "@$start" -name 'timeout-*' | wc -l)
  # No final stats: the fuzzer died before printing them (a finding).
  if [ -z "$execs" ] && [ "$crashes" -eq 0 ] && [ "$hangs" -eq 0 ]; then crashes=1; fi
  [ $((crashes + hangs)) -eq 0 ] || found=1
  rows+=("$(printf '%-18s %12s %8s %7s %8s %6s' "$t" "${execs:-?}" "${rate:-?}" "$elapsed" "$crashes" "$hangs")")
done

printf '\n%-18s %12s %8s %7s %8s %6s\n' target executions exec/s time_s crashes hangs
printf '%s\n' "${rows[@]}"
if [ "$found" -ne 0 ]; then
  echo "fuzz: findings in $build/fuzz/artifacts/ (reproduce: $build/bin/fuzz_<target> FILE)"
  exit 1
fi
