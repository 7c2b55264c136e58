# The sliding-window BA (tools/ba, docs/ba.md): library skidvio_ba, built only
# when Ceres is found (Debian: apt-get install libceres-dev); it then defines
# SKIDVIO_HAVE_CERES for its users. Without Ceres skidvio still builds and
# `skidvio run --estimator ba` says what to install. ba_config.cpp (the `ba:`
# config section) needs no Ceres and is part of skidvio_tools either way.
option(SKIDVIO_WITH_BA "Build the sliding-window BA when Ceres is found" ON)
if(NOT SKIDVIO_WITH_BA)
  message(STATUS "skidvio: BA disabled (SKIDVIO_WITH_BA=OFF)")
  return()
endif()
find_package(Ceres QUIET)
if(NOT Ceres_FOUND)
  message(STATUS "skidvio: BA disabled, Ceres not found (apt-get install libceres-dev)")
  return()
endif()
message(STATUS "skidvio: BA enabled (Ceres ${Ceres_VERSION})")
file(GLOB ba_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM ba_sources ${CMAKE_CURRENT_SOURCE_DIR}/ba_config.cpp)
add_library(skidvio_ba STATIC ${ba_sources})
target_include_directories(skidvio_ba PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skidvio_ba PUBLIC skidvio::filter skidvio::frontend skidvio::core Ceres::ceres)
target_compile_definitions(skidvio_ba PUBLIC SKIDVIO_HAVE_CERES=1)
skidvio_warnings(skidvio_ba)
