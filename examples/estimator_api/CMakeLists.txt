# A program that links the installed skidvio (docs/library.md):
#   cmake -S examples/estimator_api -B build-example -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-example
cmake_minimum_required(VERSION 3.16)
project(skidvio_estimator_api_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(skidvio 0.1 REQUIRED)
add_executable(estimator_api_example main.cpp)
target_link_libraries(estimator_api_example PRIVATE skidvio::filter skidvio::frontend skidvio::core)
