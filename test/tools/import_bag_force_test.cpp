// `skidvio import-bag --force` replaces the output folder entirely: nothing
// of an earlier import (cam0/ of a bag that had a camera) stays beside the
// new one's files, and a failed import leaves the earlier folder as it was
// (tools/run/staged_folder.h). Compiled only with the ROS1 bag packages.
#ifdef SKIDVIO_HAVE_ROSBAG

#include <catch2/catch.hpp>

#include <rosbag/bag.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/skidvio_process.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;
using skidvio::test::runSkidvio;
using skidvio::test::TempDir;

namespace {

/// A bag of 3 IMU and 2 JointState messages, and with `camera` one mono8 image.
void writeBag(const fs::path& path, bool camera) {
  rosbag::Bag bag(path.string(), rosbag::bagmode::Write);
  for (int i = 0; i < 3; ++i) {
    sensor_msgs::Imu m;
    m.header.stamp = ros::Time(1.0 + 0.005 * i);
    m.linear_acceleration.z = 9.81;
    bag.write("/imu/data", m.header.stamp, m);
  }
  for (int i = 0; i < 2; ++i) {
    sensor_msgs::JointState m;
    m.header.stamp = ros::Time(1.0 + 0.02 * i);
    m.name = {"front_left_wheel", "rear_left_wheel", "front_right_wheel", "rear_right_wheel"};
    m.velocity = {1.0, 1.0, 1.0, 1.0};
    m.position.assign(4, 0.0);
    bag.write("/joint_states", m.header.stamp, m);
  }
  if (camera) {
    sensor_msgs::Image image;
    image.header.stamp = ros::Time(1.01);
    image.encoding = "mono8";
    image.width = 4;
    image.height = 2;
    image.step = 4;
    image.data.assign(8, 128);
    bag.write("/camera/image_raw", image.header.stamp, image);
  }
  bag.close();
}

/// The names in folder other than `keep`: what an import left beside it.
std::vector<std::string> othersThan(const fs::path& folder, const std::string& keep) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().filename() != keep) names.push_back(e.path().filename().string());
  return names;
}

}  // namespace

TEST_CASE("import-bag --force: the folder holds only the new import's files", "[cli][bag]") {
  const TempDir dir;
  fs::create_directory(dir.path() / "bags");
  writeBag(dir.path() / "bags" / "camera.bag", true);
  writeBag(dir.path() / "bags" / "no_camera.bag", false);
  const std::string args = " --wheel-radius 0.1 --out out";

  const auto first = runSkidvio("import-bag bags/camera.bag" + args, dir.path());
  INFO(first.output);
  REQUIRE(first.exit_code == 0);
  REQUIRE(fs::is_regular_file(dir.path() / "out" / "cam0" / "data.csv"));
  dir.write("out/notes.txt", "not of the import");

  const auto second = runSkidvio("import-bag bags/no_camera.bag --force" + args, dir.path());
  INFO(second.output);
  REQUIRE(second.exit_code == 0);
  CHECK(fs::is_regular_file(dir.path() / "out" / "imu0" / "data.csv"));
  CHECK(fs::is_regular_file(dir.path() / "out" / "wheel0" / "data.csv"));
  CHECK_FALSE(fs::exists(dir.path() / "out" / "cam0"));
  CHECK_FALSE(fs::exists(dir.path() / "out" / "notes.txt"));
  CHECK_FALSE(fs::exists(dir.path() / "out" / "INCOMPLETE"));
  CHECK(othersThan(dir.path(), "out") == std::vector<std::string>{"bags"});  // no staging folder left

  // A failed import: the earlier folder stays as it was, nothing is left beside it.
  dir.write("bags/not_a.bag", "not a bag\n");
  const auto failed = runSkidvio("import-bag bags/not_a.bag --force" + args, dir.path());
  INFO(failed.output);
  CHECK(failed.exit_code == 2);
  CHECK(fs::is_regular_file(dir.path() / "out" / "imu0" / "data.csv"));
  CHECK_FALSE(fs::exists(dir.path() / "out" / "INCOMPLETE"));
  CHECK(othersThan(dir.path(), "out") == std::vector<std::string>{"bags"});
}

TEST_CASE("import-bag --force: a non-empty folder that is no dataset is refused and left alone", "[cli][bag]") {
  const TempDir dir;
  writeBag(dir.path() / "camera.bag", true);
  dir.write("home/notes.txt", "a user's file");
  const auto r = runSkidvio("import-bag camera.bag --wheel-radius 0.1 --force --out home", dir.path());
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("is not a dataset folder") != std::string::npos);
  CHECK(dir.read("home/notes.txt") == "a user's file");
  CHECK(othersThan(dir.path() / "home", "notes.txt").empty());
}

#endif  // SKIDVIO_HAVE_ROSBAG
