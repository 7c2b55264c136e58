#!/usr/bin/env bash
# The aarch64 (arm64) build (docs/build.md, "aarch64 (cross-compiled, tested
# under qemu)"): cross-compiled with Debian's crossbuild-essential-arm64
# against an arm64 sysroot of Debian's -dev packages, and the whole test suite
# run under qemu-user-static.
#
#   scripts/cross_aarch64.sh          # setup, build, test
#   scripts/cross_aarch64.sh setup    # host packages and the sysroot only
#   scripts/cross_aarch64.sh build    # configure and build build-aarch64/
#   scripts/cross_aarch64.sh test [ctest args]   # ctest under qemu
#
# SKIDVIO_AARCH64_SYSROOT (default /opt/skidvio-sysroot-arm64) is where the
# sysroot goes; SKIDVIO_JOBS the parallelism; BUILD_TYPE the build type.
#
# Why a sysroot and not multiarch (:arm64 packages in the host's dpkg):
# libopencv-dev (the only package with OpenCVConfig.cmake), libyaml-cpp-dev,
# libgoogle-glog-dev and libgflags-dev (Ceres) are not Multi-Arch: same, and
# libopencv-imgcodecs406's tree (gdal, ...) has more such packages, so apt
# would remove the amd64 -dev packages that the native build needs. The
# sysroot is made by mmdebstrap from the Debian mirror, outside the host's
# dpkg database; the host gets only the cross toolchain, qemu and mmdebstrap.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD

sysroot=${SKIDVIO_AARCH64_SYSROOT:-/opt/skidvio-sysroot-arm64}
export SKIDVIO_AARCH64_SYSROOT=$sysroot  # read by scripts/aarch64-toolchain.cmake
build=$src/build-aarch64
jobs=${SKIDVIO_JOBS:-$(nproc)}

host_packages=(crossbuild-essential-arm64 qemu-user-static mmdebstrap cmake make python3)
# What the project's CMakeLists find (scripts/setup.sh has the native list).
# ROS is left out: the build configures without it, as on a host without ROS.
sysroot_packages=(libstdc++-12-dev libeigen3-dev libopencv-dev libyaml-cpp-dev catch2 libcli11-dev
                  libbenchmark-dev nlohmann-json3-dev libceres-dev)

as_root() {
  if [ "$(id -u)" -eq 0 ]; then
    "$@"
  elif command -v sudo >/dev/null 2>&1; then
    sudo "$@"
  else
    echo "cross_aarch64: error: need root or sudo for: $*" >&2
    exit 1
  fi
}

setup() {
  local missing=() p
  for p in "${host_packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "cross_aarch64: installing host packages: ${missing[*]}"
    as_root apt-get update -qq
    # --no-remove: fail rather than take away anything the native build uses.
    DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq --no-install-recommends --no-remove "${missing[@]}"
  fi

  # The stamp names the packages and the fixups below (their version): a
  # change to either makes the sysroot anew.
  local stamp=$sysroot/.skidvio-sysroot want="fixups 3: ${sysroot_packages[*]}"
  if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
    echo "cross_aarch64: sysroot $sysroot is up to date"
    return
  fi
  local codename
  # shellcheck disable=SC1091
  codename=$(. /etc/os-release && echo "$VERSION_CODENAME")
  echo "cross_aarch64: making the arm64 sysroot $sysroot (Debian $codename: ${sysroot_packages[*]} and their dependencies)"
  as_root rm -rf "$sysroot.new"
  # extract: the packages and their dependencies unpacked, no maintainer
  # script run (they would need arm64 binaries to run, and binfmt_misc is
  # not available in a container).
  as_root mmdebstrap --quiet --mode=root --variant=extract --arch=arm64 \
    --include="$(IFS=,; echo "${sysroot_packages[*]}")" "$codename" "$sysroot.new" \
    "deb http://deb.debian.org/debian $codename main" \
    "deb http://deb.debian.org/debian $codename-updates main" \
    "deb http://deb.debian.org/debian-security $codename-security main"
  # What the maintainer scripts would have done that the build needs:
  # update-alternatives' libblas.so(.3) and liblapack.so(.3) (libopencv_core
  # and Ceres link them), set to ATLAS as apt sets them (priority 35 over the
  # reference BLAS's 10; libceres-dev pulls in libatlas-base-dev).
  local lib=$sysroot.new/usr/lib/aarch64-linux-gnu l
  for l in atlas/libblas.so.3 atlas/libblas.so atlas/liblapack.so.3 atlas/liblapack.so; do
    as_root ln -sfn "$l" "$lib/$(basename "$l")"
  done
  # Some CMake packages name libraries by absolute path (Debian's
  # CeresTargets.cmake: /usr/lib/aarch64-linux-gnu/liblapack.so, ...), which
  # neither CMake's nor the linker's sysroot re-roots: point them into it.
  local f
  while read -r f; do
    as_root sed -i "s#\([\";]\)/usr/lib/aarch64-linux-gnu/lib#\1$sysroot/usr/lib/aarch64-linux-gnu/lib#g" "$f"
    echo "cross_aarch64: library paths re-rooted in ${f#"$sysroot.new"}"
  done < <(grep -rlE '[";]/usr/lib/aarch64-linux-gnu/lib' "$sysroot.new/usr/lib/aarch64-linux-gnu/cmake" \
             "$sysroot.new/usr/lib/cmake" "$sysroot.new/usr/share/cmake" 2>/dev/null || true)
  # qemu -L prefixes every path that exists in the sysroot: a /tmp or /dev
  # there would shadow the host's for the tests.
  as_root rm -rf "$sysroot.new/tmp" "$sysroot.new/dev"
  check_sysroot "$sysroot.new"
  as_root rm -rf "$sysroot"
  as_root mv "$sysroot.new" "$sysroot"
  echo "$want" | as_root tee "$stamp" >/dev/null
  echo "cross_aarch64: sysroot ready ($(du -sh "$sysroot" | cut -f1))"
}

# Every library that a sysroot library needs is in the sysroot: the linker
# and qemu's loader would otherwise fail much later, on one test.
check_sysroot() {
  local root=$1 f n missing=()
  local dirs=(usr/lib/aarch64-linux-gnu lib/aarch64-linux-gnu usr/lib lib)
  while read -r n; do
    local found=
    for d in "${dirs[@]}"; do [ -e "$root/$d/$n" ] && found=1 && break; done
    [ -n "$found" ] || missing+=("$n")
  done < <(for f in "$root"/usr/lib/aarch64-linux-gnu/*.so*; do
             [ -f "$f" ] && aarch64-linux-gnu-readelf -d "$f" 2>/dev/null | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'
           done | sort -u)
  if [ ${#missing[@]} -gt 0 ]; then
    echo "cross_aarch64: error: libraries needed in the sysroot but missing: ${missing[*]}" >&2
    exit 1
  fi
}

build_tree() {
  local launcher=()
  command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S . -B "$build" -DCMAKE_TOOLCHAIN_FILE="$src/scripts/aarch64-toolchain.cmake" \
    -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" "${launcher[@]}" >/dev/null
  local t0=$SECONDS
  cmake --build "$build" -j "$jobs"
  echo "cross_aarch64: built $build ($(file -b "$build/bin/skidvio" | cut -d, -f1-2)) in $((SECONDS - t0)) s"
}

run_tests() {
  local log=$build/ctest-aarch64.log t0=$SECONDS rc
  # binfmt_misc is usually not there in a container: the tests start the
  # aarch64 executables through qemu-aarch64-static explicitly (the toolchain
  # file's CMAKE_CROSSCOMPILING_EMULATOR, test/CMakeLists.txt's SKIDVIO_EMULATOR).
  set +e
  ctest --test-dir "$build" --output-on-failure -j "$jobs" "$@" 2>&1 | tee "$log"
  rc=${PIPESTATUS[0]}
  set -e
  local summary
  summary=$(grep -E 'tests passed, [0-9]+ tests failed out of' "$log" | tail -n1 || true)
  echo "cross_aarch64: under qemu-aarch64: ${summary:-no ctest summary} in $((SECONDS - t0)) s wall (log: $log)"
  return "$rc"
}

step=${1:-all}
[ $# -gt 0 ] && shift
case $step in
  setup) setup ;;
  build) build_tree ;;
  test) run_tests "$@" ;;
  all) setup; build_tree; run_tests "$@" ;;
  *) echo "usage: scripts/cross_aarch64.sh [setup|build|test [ctest args]|all [ctest args]]" >&2; exit 2 ;;
esac
