# ROS1 bag import (docs/bag_import.md): library skidvio_bag, built only when
# Debian's ROS1 bag packages are found. No ROS install is needed, only
#   apt-get install librosbag-storage-dev libsensor-msgs-dev libnav-msgs-dev libgeographiclib-dev
# Their catkin/ament CMake configs are not usable outside a ROS workspace, so
# headers and libraries are found directly. Without them skidvio still builds
# and `skidvio import-bag` says what to install (SKIDVIO_HAVE_ROSBAG unset).
option(SKIDVIO_WITH_ROSBAG "Build the ROS1 bag import when its Debian packages are found" ON)
if(NOT SKIDVIO_WITH_ROSBAG)
  message(STATUS "skidvio: ROS1 bag import disabled (SKIDVIO_WITH_ROSBAG=OFF)")
  return()
endif()

skidvio_find_system(SKIDVIO_BAG
  HEADERS rosbag/bag.h sensor_msgs/Imu.h nav_msgs/Odometry.h GeographicLib/LocalCartesian.hpp roslz4/lz4s.h bzlib.h
  LIBRARIES rosbag_storage roscpp_serialization rostime cpp_common console_bridge GeographicLib roslz4 bz2)
set(_bag_missing ${SKIDVIO_BAG_MISSING})
set(_bag_libraries ${SKIDVIO_BAG_LIBRARIES})
# rosbag/bag.h includes pluginlib, which Debian installs in nested folders.
set(_bag_nested_dirs "")
foreach(_pair "pluginlib:pluginlib/class_loader.hpp" "class_loader:class_loader/class_loader.hpp"
        "rcutils:rcutils/types.h" "rcpputils:rcpputils/filesystem_helper.hpp"
        "ament_index_cpp:ament_index_cpp/get_package_prefix.hpp")
  string(REPLACE ":" ";" _pair "${_pair}")
  list(GET _pair 0 _dir)
  list(GET _pair 1 _header)
  string(MAKE_C_IDENTIFIER "SKIDVIO_BAG_DIR_${_dir}" _var)
  find_path(${_var} ${_header} PATH_SUFFIXES ${_dir})
  if(${_var})
    list(APPEND _bag_nested_dirs ${${_var}})
  else()
    list(APPEND _bag_missing ${_header})
  endif()
endforeach()
if(_bag_missing)
  message(STATUS "skidvio: ROS1 bag import disabled, not found: ${_bag_missing} "
                 "(apt-get install librosbag-storage-dev libsensor-msgs-dev libnav-msgs-dev libgeographiclib-dev)")
  return()
endif()

message(STATUS "skidvio: ROS1 bag import enabled")
file(GLOB bag_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(skidvio_bag STATIC ${bag_sources})
target_include_directories(skidvio_bag PUBLIC ${PROJECT_SOURCE_DIR})
# SYSTEM: the ROS headers are not ours to keep warning-free.
target_include_directories(skidvio_bag SYSTEM PUBLIC ${_bag_nested_dirs})
target_link_libraries(skidvio_bag PUBLIC skidvio::core ${_bag_libraries} ${OpenCV_LIBS})
target_compile_definitions(skidvio_bag PUBLIC SKIDVIO_HAVE_ROSBAG=1)
skidvio_warnings(skidvio_bag)
