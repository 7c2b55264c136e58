#!/usr/bin/env bash
# The library others link (docs/library.md), from an installed tree: cmake
# --install into a fresh prefix, build examples/estimator_api against it with
# find_package(skidvio), and run it on a dataset simulated by the installed
# skidvio (which finds its configs in share/skidvio). Its keyframe poses must
# be, byte for byte, what the installed `skidvio run` writes wheel-inertial.
#   test/install/installed_example.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

cmake --install "$build" --prefix "$prefix" > "$tmp/install.log"
for f in include/skidvio/filter/estimator.h include/skidvio/core/pose.h lib/libskidvio_filter.a \
         lib/libskidvio_core.a lib/cmake/skidvio/skidvioConfig.cmake share/skidvio/config/sim_robot.yaml bin/skidvio; do
  [ -e "$prefix/$f" ] || { echo "FAILED: $f not installed"; exit 1; }
done
# Nothing of tools/ or ROS in the installed headers.
if grep -rlE '#include "tools/|#include <ros/' "$prefix/include/skidvio"; then
  echo "FAILED: installed headers include tools/ or ROS"
  exit 1
fi

# skidvio_DIR as well: a cross toolchain re-roots CMAKE_PREFIX_PATH into its sysroot.
cmake -S "$src/examples/estimator_api" -B "$tmp/example" -DCMAKE_PREFIX_PATH="$prefix" \
  -Dskidvio_DIR="$prefix/lib/cmake/skidvio" \
  -DCMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER:-}" > "$tmp/configure.log"
cmake --build "$tmp/example" -j2 > "$tmp/build.log" || { tail -n 30 "$tmp/build.log"; exit 1; }

# A cross build's executables run through its emulator (SKIDVIO_EMULATOR, test/CMakeLists.txt);
# its example is built with the same toolchain, which cmake reads from CMAKE_TOOLCHAIN_FILE.
read -ra emulator <<< "${SKIDVIO_EMULATOR:-}"
cd "$tmp"  # not the source tree: the installed skidvio must find share/skidvio itself
printf 'max_duration_s: 20\n' > scenario.yaml
"${emulator[@]}" "$prefix/bin/skidvio" simulate --scenario short --seed 5 --scenario-file scenario.yaml --out data > simulate.log
"${emulator[@]}" "$tmp/example/estimator_api_example" data/config.yaml data example.tum
"${emulator[@]}" "$prefix/bin/skidvio" run --dataset data --set filter.use_camera=false --out run --quiet > run.log
if ! cmp example.tum run/trajectory.tum; then
  echo "FAILED: the example's keyframe poses differ from skidvio run's"
  exit 1
fi
echo "example.tum: $(grep -vc '^#' example.tum) keyframe poses, identical to skidvio run's trajectory.tum"
