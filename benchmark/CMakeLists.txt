# Google Benchmark targets (Debian libbenchmark-dev). Sources live in
# test/benchmarks/ beside the test support they share. Run on one core:
#   build/bin/bench_frontend --benchmark_repetitions=10
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: benchmarks are not built")
  return()
endif()

add_executable(bench_frontend ${PROJECT_SOURCE_DIR}/test/benchmarks/frontend_benchmark.cpp)
target_link_libraries(bench_frontend PRIVATE skidvio_tools benchmark::benchmark)
target_include_directories(bench_frontend PRIVATE ${PROJECT_SOURCE_DIR}/test)
skidvio_warnings(bench_frontend)

add_executable(bench_estimator ${PROJECT_SOURCE_DIR}/test/benchmarks/estimator_benchmark.cpp)
target_link_libraries(bench_estimator PRIVATE skidvio_tools benchmark::benchmark)
target_include_directories(bench_estimator PRIVATE ${PROJECT_SOURCE_DIR}/test)
target_compile_definitions(bench_estimator PRIVATE SKIDVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
skidvio_warnings(bench_estimator)

add_executable(bench_pipeline ${PROJECT_SOURCE_DIR}/test/benchmarks/pipeline_benchmark.cpp)
target_link_libraries(bench_pipeline PRIVATE skidvio_tools benchmark::benchmark)
target_include_directories(bench_pipeline PRIVATE ${PROJECT_SOURCE_DIR}/test)
target_compile_definitions(bench_pipeline PRIVATE SKIDVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
skidvio_warnings(bench_pipeline)
