// skidvio_ros: the live ROS1 node (docs/ros.md).
//   skidvio_ros _config:=config/husky_rl_test1.yaml _import_config:=config/bag_import/husky_rl_test1.yaml
// SIGINT or SIGTERM ends the data: what is queued is processed and
// published, ~output_dir (if set) gets its files, then the node exits 0.
// Exit 2: unusable parameters or config (the reason on stderr).
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <csignal>
#include <iostream>
#include <optional>

#include "core/error.h"
#include "tools/ros/skidvio_node.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void requestStop(int) { g_stop = 1; }

}  // namespace

int main(int argc, char** argv) {
  // Our own handler: the node must still publish after the signal, which
  // roscpp's default handler (an immediate shutdown) would prevent.
  ros::init(argc, argv, "skidvio", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, requestStop);
  std::signal(SIGTERM, requestStop);
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::optional<skidvio::ros_node::SkidvioNode> node;
  try {
    node.emplace(nh, private_nh, skidvio::ros_node::readNodeOptions(private_nh));
  } catch (const std::exception& e) {
    std::cerr << "skidvio_ros: error: " << e.what() << "\n";
    ros::shutdown();
    return 2;
  }
  while (ros::ok() && !g_stop && node->fatalError().empty())
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
  int code = 0;
  if (!node->fatalError().empty()) {
    std::cerr << "skidvio_ros: error: " << node->fatalError() << "\n";
    code = 2;
  }
  try {
    node->finish();
  } catch (const std::exception& e) {
    std::cerr << "skidvio_ros: error: " << e.what() << "\n";
    code = 1;
  }
  std::cout << node->summaryText();
  // Let the last messages leave before the connections close.
  ros::WallDuration(0.2).sleep();
  ros::shutdown();
  return code;
}
