# The live ROS1 node skidvio_ros (docs/ros.md): built only when the bag import
# is (tools/bag) and Debian's roscpp, tf2_ros, topic_tools and message
# packages are found. No ROS install beyond apt:
#   apt-get install libroscpp-dev libtf2-ros-dev libtopic-tools-dev libnav-msgs-dev
#                   libgeometry-msgs-dev libdiagnostic-msgs-dev ros-core
# As for the bag import, their catkin CMake configs need a ROS workspace, so
# headers and libraries are found directly. -DSKIDVIO_WITH_ROS=OFF leaves it out.
option(SKIDVIO_WITH_ROS "Build the ROS1 node when its Debian packages are found" ON)
if(NOT SKIDVIO_WITH_ROS)
  message(STATUS "skidvio: ROS1 node disabled (SKIDVIO_WITH_ROS=OFF)")
  return()
endif()
if(NOT TARGET skidvio_bag)
  message(STATUS "skidvio: ROS1 node disabled: it needs the bag import (tools/bag)")
  return()
endif()

skidvio_find_system(SKIDVIO_ROS
  HEADERS ros/ros.h tf2_ros/transform_broadcaster.h topic_tools/shape_shifter.h nav_msgs/Path.h
          geometry_msgs/PoseWithCovarianceStamped.h diagnostic_msgs/DiagnosticArray.h
  LIBRARIES roscpp rosconsole roscpp_serialization rostime xmlrpcpp cpp_common tf2_ros tf2 topic_tools
            boost_system)
if(SKIDVIO_ROS_MISSING)
  message(STATUS "skidvio: ROS1 node disabled, not found: ${SKIDVIO_ROS_MISSING} (apt-get install libroscpp-dev "
                 "libtf2-ros-dev libtopic-tools-dev libgeometry-msgs-dev libdiagnostic-msgs-dev)")
  return()
endif()

message(STATUS "skidvio: ROS1 node enabled (skidvio_ros)")
# The node's pieces as a library, so tests can link them; main.cpp is the executable.
add_library(skidvio_ros_node STATIC node_options.cpp ros_messages.cpp skidvio_node.cpp)
target_link_libraries(skidvio_ros_node PUBLIC skidvio_tools skidvio_bag ${SKIDVIO_ROS_LIBRARIES})
skidvio_warnings(skidvio_ros_node)
add_executable(skidvio_ros main.cpp)
target_link_libraries(skidvio_ros PRIVATE skidvio_ros_node)
skidvio_warnings(skidvio_ros)
install(TARGETS skidvio_ros RUNTIME DESTINATION bin)
