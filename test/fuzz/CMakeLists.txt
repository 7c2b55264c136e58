# The fuzz targets (test/fuzz/README.md): one file <name>_fuzzer.cpp per
# parser, each defining LLVMFuzzerTestOneInput over the real parser.
#   SKIDVIO_FUZZ=ON (clang): fuzz_<name>, the libFuzzer executables that
#     scripts/fuzz.sh runs.
#   the normal build: replay_<name>, the same target over its seed corpus
#     corpus/<name>/ and every crash found, regressions/<name>/, one ctest
#     entry each (fuzz:replay_<name>).
function(skidvio_fuzz_target name)
  foreach(lib ${ARGN})
    if(NOT TARGET ${lib})
      return()  # e.g. the bag targets without the ROS1 packages
    endif()
  endforeach()
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzzer.cpp)
  if(SKIDVIO_FUZZ)
    add_executable(fuzz_${name} ${source})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set(exe fuzz_${name})
  else()
    add_executable(replay_${name} ${source} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    set(exe replay_${name})
    add_test(NAME fuzz:replay_${name}
             COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(fuzz:replay_${name} PROPERTIES TIMEOUT 60)
  endif()
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/test)
  target_link_libraries(${exe} PRIVATE ${ARGN})
  skidvio_warnings(${exe})
endfunction()

skidvio_fuzz_target(imu_csv skidvio::core)
skidvio_fuzz_target(wheel_csv skidvio::core)
skidvio_fuzz_target(image_list_csv skidvio::core)
skidvio_fuzz_target(tracks_csv skidvio::core)
skidvio_fuzz_target(groundtruth_csv skidvio::core)
skidvio_fuzz_target(gps_csv skidvio::core)
skidvio_fuzz_target(tum_trajectory skidvio::core)
skidvio_fuzz_target(xi_csv skidvio::core)
skidvio_fuzz_target(pose_cov_csv skidvio::core)
skidvio_fuzz_target(png_image skidvio::frontend)
skidvio_fuzz_target(run_config_yaml skidvio_tools)
skidvio_fuzz_target(bag_import_yaml skidvio_bag)
skidvio_fuzz_target(bag_import skidvio_bag)
