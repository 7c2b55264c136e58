cmake_minimum_required(VERSION 3.16)
project(skidvio VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the estimator is meant to be measured, and Debug Eigen
# is ~20x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SKIDVIO_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SKIDVIO_BUILD_BENCHMARKS "Build Google Benchmark targets (if found)" ON)
# libFuzzer targets (test/fuzz/README.md, scripts/fuzz.sh): everything is
# then built with ASan, UBSan and libFuzzer's coverage, so clang only.
option(SKIDVIO_FUZZ "Build the libFuzzer targets of test/fuzz (clang)" OFF)
if(SKIDVIO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SKIDVIO_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs video features2d calib3d)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

include(cmake/SkidvioModule.cmake)

add_subdirectory(core)
add_subdirectory(frontend)
add_subdirectory(filter)
add_subdirectory(tools)
include(cmake/SkidvioInstall.cmake)

if(SKIDVIO_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()

if(SKIDVIO_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  enable_testing()
  add_subdirectory(test)
endif()
# The fuzz targets, or (tests on) their replays over corpus and regressions.
if(SKIDVIO_FUZZ OR SKIDVIO_BUILD_TESTS)
  add_subdirectory(test/fuzz)
endif()
