# The simulator and the evaluation are libraries so that tests can link them;
# the skidvio executable only parses arguments and dispatches.
file(GLOB tool_lib_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/eval/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/doctor/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/run/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ba/ba_config.cpp)
# The sliding-window BA (tools/ba, docs/ba.md): only when Ceres is found.
add_subdirectory(ba)
if(tool_lib_sources)
  add_library(skidvio_tools STATIC ${tool_lib_sources})
  target_include_directories(skidvio_tools PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(skidvio_tools PUBLIC skidvio::filter skidvio::frontend skidvio::core)
  # Evaluation reports are written as JSON (tools/eval/evaluation_report_format.cpp).
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(skidvio_tools PUBLIC nlohmann_json::nlohmann_json)
  # compare, montecarlo and the image renderer run worker threads.
  find_package(Threads REQUIRED)
  target_link_libraries(skidvio_tools PUBLIC Threads::Threads)
  if(TARGET skidvio_ba)
    target_link_libraries(skidvio_tools PUBLIC skidvio_ba)
  endif()
  skidvio_warnings(skidvio_tools)
else()
  add_library(skidvio_tools INTERFACE)
  target_link_libraries(skidvio_tools INTERFACE skidvio::filter skidvio::frontend skidvio::core)
endif()

# ROS1 bag import (tools/bag, docs/bag_import.md): only when its Debian packages
# are found; it then defines SKIDVIO_HAVE_ROSBAG for the tools' users.
add_subdirectory(bag)
if(TARGET skidvio_bag)
  target_link_libraries(skidvio_tools INTERFACE skidvio_bag)
endif()

# The live ROS1 node (tools/ros, docs/ros.md): only with the bag import and
# Debian's roscpp packages.
add_subdirectory(ros)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(skidvio ${cli_sources})
target_link_libraries(skidvio PRIVATE skidvio_tools CLI11::CLI11)
# Where the shipped configs are found from any build folder (tools/cli/default_paths.h).
target_compile_definitions(skidvio PRIVATE SKIDVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
skidvio_warnings(skidvio)

# cmake --install: the executable, and the shipped configs and scripts under
# share/skidvio/, where the installed skidvio looks for them.
install(TARGETS skidvio RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION share/skidvio/config)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/ DESTINATION share/skidvio/scripts USE_SOURCE_PERMISSIONS)
