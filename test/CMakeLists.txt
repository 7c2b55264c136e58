include(Catch)

# Catch2's main is compiled once; each module's tests are one executable so a
# change to one test file rebuilds little.
add_library(skidvio_test_main STATIC support/test_main.cpp)
target_link_libraries(skidvio_test_main PUBLIC Catch2::Catch2 Eigen3::Eigen)
target_include_directories(skidvio_test_main PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})

function(skidvio_test_suite name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources})
  target_link_libraries(test_${name} PRIVATE skidvio_test_main ${ARGN})
  target_compile_definitions(test_${name} PRIVATE
    SKIDVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  skidvio_warnings(test_${name})
  # -w NoTests: an entry that matches no test case fails (Catch2 v2 exits 0
  # on "No tests ran", which hid 11 cases whose names held a ';').
  catch_discover_tests(test_${name} TEST_PREFIX "${name}: " EXTRA_ARGS -w NoTests
    PROPERTIES ENVIRONMENT "SKIDVIO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# The explicit (dense) forms of the MSCKF steps: Givens nullspace projection
# and QR compression. The updater works in normal-equation form
# (filter/feature_elimination.h); the tests use these as its references.
add_library(skidvio_test_reference STATIC support/givens_triangularization.cpp support/nullspace_projection.cpp
                                          support/measurement_compression.cpp)
target_link_libraries(skidvio_test_reference PUBLIC skidvio::core)
target_include_directories(skidvio_test_reference PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
skidvio_warnings(skidvio_test_reference)

skidvio_test_suite(core skidvio::core)
skidvio_test_suite(frontend skidvio::frontend)
skidvio_test_suite(filter skidvio::filter skidvio_test_reference)
skidvio_test_suite(tools skidvio_tools)
set(_test_modules core frontend filter tools)
# The BA's factors, marginalization and window (tools/ba): only when it is built.
if(TARGET skidvio_ba)
  skidvio_test_suite(ba skidvio_ba skidvio_tools)
  list(APPEND _test_modules ba)
endif()
# Heap allocations in the hot paths (counting_allocator.cpp replaces malloc
# for this executable only).
skidvio_test_suite(allocation skidvio_tools)
list(APPEND _test_modules allocation)
if(TARGET skidvio_ros_node)
  skidvio_test_suite(ros skidvio_ros_node)
  list(APPEND _test_modules ros)
endif()
# A cross build (scripts/cross_aarch64.sh, scripts/aarch64-toolchain.cmake)
# runs its executables through an emulator (qemu-aarch64-static): ctest and
# catch_discover_tests do so by themselves through CMAKE_CROSSCOMPILING_EMULATOR;
# the tests that start an executable themselves read it as SKIDVIO_EMULATOR
# (a command line; empty in a native build).
set(SKIDVIO_EMULATOR "")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " SKIDVIO_EMULATOR)
endif()

# test/tools/cli_test.cpp runs the built executable.
if(TARGET test_tools)
  target_compile_definitions(test_tools PRIVATE SKIDVIO_EXECUTABLE="$<TARGET_FILE:skidvio>"
                                                SKIDVIO_EMULATOR="${SKIDVIO_EMULATOR}")
  add_dependencies(test_tools skidvio)
endif()

# skidvio eval against an independent pure-Python recomputation of every
# metric (evo itself cannot be installed here; docs/evaluation.md).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME tools:eval_matches_reference_computation
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/eval_reference.py --skidvio $<TARGET_FILE:skidvio>)
endif()

# A real Husky bag end to end (docs/real_data.md): needs the bag import (ROS1
# packages) and the bag in ../shared/data beside the source tree; skipped
# (exit 77) without the bag.
if(TARGET skidvio_bag AND Python3_Interpreter_FOUND)
  add_test(NAME real_data:husky_rl_test1_gps_rmse
           COMMAND ${PROJECT_SOURCE_DIR}/test/real_data/husky_rl_test1.sh $<TARGET_FILE:skidvio> ${PROJECT_SOURCE_DIR})
  set_tests_properties(real_data:husky_rl_test1_gps_rmse PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The installed library (docs/library.md): cmake --install into a temporary
# prefix, examples/estimator_api built against it and run.
add_test(NAME install:example_from_installed_tree
         COMMAND ${PROJECT_SOURCE_DIR}/test/install/installed_example.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install:example_from_installed_tree PROPERTIES TIMEOUT 300)

# skidvio_ros live (docs/ros.md): a real roscore, a bag played into the node,
# what it publishes against `run` on the imported bag. Each starts and stops
# its own roscore on a free port. Skipped (77) without roscore, rosbag or
# python3-rosbag; the Husky case also without the bag.
find_program(SKIDVIO_ROSCORE roscore)
find_program(SKIDVIO_ROSBAG rosbag)
if(TARGET skidvio_ros AND SKIDVIO_ROSCORE AND SKIDVIO_ROSBAG)
  foreach(_case husky sim)
    add_test(NAME ros:node_playback_${_case}
             COMMAND ${PROJECT_SOURCE_DIR}/test/ros/ros_node_playback.sh ${_case} $<TARGET_FILE:skidvio>
                     $<TARGET_FILE:skidvio_ros> ${PROJECT_SOURCE_DIR})
    set_tests_properties(ros:node_playback_${_case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400)
  endforeach()
endif()

# Every Catch2 test case is exactly one ctest entry (scripts/check_test_registration.py).
if(Python3_Interpreter_FOUND)
  add_test(NAME meta:every_test_case_is_a_ctest_entry
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_test_registration.py
                   ${CMAKE_BINARY_DIR} ${_test_modules})
endif()

# The script tests start skidvio (or a test executable) themselves: in a cross
# build they get the emulator, and the installed-tree test the toolchain to
# build the example with (CMake reads CMAKE_TOOLCHAIN_FILE from the environment).
# The ROS and real-bag tests are not here: the cross build has no ROS.
if(SKIDVIO_EMULATOR)
  foreach(_test tools:eval_matches_reference_computation install:example_from_installed_tree
                meta:every_test_case_is_a_ctest_entry)
    if(TEST ${_test})
      set_property(TEST ${_test} APPEND PROPERTY ENVIRONMENT "SKIDVIO_EMULATOR=${SKIDVIO_EMULATOR}")
    endif()
  endforeach()
  set_property(TEST install:example_from_installed_tree APPEND PROPERTY ENVIRONMENT
               "CMAKE_TOOLCHAIN_FILE=${CMAKE_TOOLCHAIN_FILE}")
endif()
