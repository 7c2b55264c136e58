#!/usr/bin/env bash
# Builds skidvio with AddressSanitizer and UndefinedBehaviorSanitizer
# (gcc, -fsanitize=address,undefined) in build-asan/ and runs the whole
# ctest suite there; the first report of either ends its test with a
# failure (halt_on_error). Prints ctest's result and the wall time.
# docs/build.md "Sanitizers and fuzzing". Extra arguments go to ctest.
#
#   scripts/sanitize.sh [-R REGEX] ...
set -euo pipefail
cd "$(dirname "$0")/.."
build=${SKIDVIO_ASAN_BUILD:-build-asan}
jobs=${SKIDVIO_JOBS:-2}
start=$(date +%s)
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g"
# RelWithDebInfo: optimized as the suite's timings expect, with line numbers in the reports.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DSKIDVIO_BUILD_BENCHMARKS=OFF "${launcher[@]}"
cmake --build "$build" -j "$jobs"
built=$(date +%s)
# detect_leaks=0: ROS's and OpenCV's one-time allocations at exit are not ours;
# the rest halts at the first report with a non-zero exit, which fails the test.
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=0:detect_stack_use_after_return=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
# Tests that configure a project of their own (the installed-library
# example) build it with the same flags: CMake reads these for a new build.
export CXXFLAGS="$flags" LDFLAGS="-fsanitize=address,undefined"
status=0
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 3000 "$@" || status=$?
end=$(date +%s)
echo "sanitize: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s; ctest exit $status"
exit $status
