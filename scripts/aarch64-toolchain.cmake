# CMake toolchain for the aarch64 (arm64) cross build, scripts/cross_aarch64.sh
# (docs/build.md, "aarch64 (cross-compiled, tested under qemu)").
#
# Compilers: Debian's crossbuild-essential-arm64 (aarch64-linux-gnu-g++, with
# its own arm64 glibc and libstdc++ under /usr/aarch64-linux-gnu).
# Libraries: an arm64 Debian sysroot of the project's -dev packages,
# SKIDVIO_AARCH64_SYSROOT (default /opt/skidvio-sysroot-arm64), made by the
# script from the Debian mirror. A sysroot and not multiarch: libopencv-dev
# (which alone holds OpenCVConfig.cmake), libyaml-cpp-dev, libgoogle-glog-dev
# and libgflags-dev are not Multi-Arch: same, so their :arm64 packages would
# make apt remove the amd64 ones the native build uses.
#
# Tests run under qemu-user-static: ctest and catch_discover_tests through
# CMAKE_CROSSCOMPILING_EMULATOR, the tests that start a built executable
# themselves through SKIDVIO_EMULATOR (test/CMakeLists.txt).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

if(DEFINED ENV{SKIDVIO_AARCH64_SYSROOT})
  set(SKIDVIO_AARCH64_SYSROOT "$ENV{SKIDVIO_AARCH64_SYSROOT}")
else()
  set(SKIDVIO_AARCH64_SYSROOT /opt/skidvio-sysroot-arm64)
endif()
if(NOT EXISTS "${SKIDVIO_AARCH64_SYSROOT}/usr/lib/aarch64-linux-gnu")
  message(FATAL_ERROR "no arm64 sysroot at ${SKIDVIO_AARCH64_SYSROOT}: run scripts/cross_aarch64.sh setup")
endif()

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# --sysroot: the sysroot's /usr/include and /usr/lib/aarch64-linux-gnu replace
# the host's (the cross g++ otherwise searches the host /usr/include).
set(CMAKE_SYSROOT "${SKIDVIO_AARCH64_SYSROOT}")
# try_compile projects see the same sysroot.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES SKIDVIO_AARCH64_SYSROOT)

# Libraries, headers and CMake packages from the sysroot only; programs
# (python3, the host tools) from the host.
set(CMAKE_FIND_ROOT_PATH "${SKIDVIO_AARCH64_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# The shared libraries' own dependencies (libopencv_* -> libgdal, ...) are
# looked up in the sysroot, not in the cross toolchain's directories only.
set(_skidvio_rpath_link "")
foreach(_dir usr/lib/aarch64-linux-gnu lib/aarch64-linux-gnu usr/lib)
  string(APPEND _skidvio_rpath_link " -Wl,-rpath-link,${SKIDVIO_AARCH64_SYSROOT}/${_dir}")
endforeach()
set(CMAKE_EXE_LINKER_FLAGS_INIT "${_skidvio_rpath_link}")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "${_skidvio_rpath_link}")

# -L: the arm64 dynamic loader and libraries come from the sysroot.
find_program(SKIDVIO_QEMU_AARCH64 qemu-aarch64-static)
if(SKIDVIO_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR "${SKIDVIO_QEMU_AARCH64};-L;${SKIDVIO_AARCH64_SYSROOT}")
endif()
