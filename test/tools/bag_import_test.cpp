// ROS1 bag import (tools/bag, docs/bag_import.md). Compiled only with the
// ROS1 bag packages (SKIDVIO_HAVE_ROSBAG); the bags are written here with the
// same rosbag library, in every compression, and read back field by field.
#ifdef SKIDVIO_HAVE_ROSBAG

#include <catch2/catch.hpp>

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/NavSatFix.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/error.h"
#include "support/temp_dir.h"
#include "tools/bag/bag_import_options.h"
#include "tools/bag/bag_importer.h"
#include "tools/bag/bag_topics.h"
#include "tools/bag/image_conversion.h"
#include "tools/bag/wheel_speeds.h"

using namespace skidvio;
using namespace skidvio::bag;
using skidvio::test::TempDir;

namespace {

ros::Time rosTime(double seconds) { return ros::Time(seconds); }
ros::Time rosTimeNs(TimeNs t_ns) { return ros::Time().fromNSec(static_cast<std::uint64_t>(t_ns)); }

sensor_msgs::Imu imuMessage(TimeNs t_ns, const Vec3& w, const Vec3& a, const std::string& frame = "imu_link") {
  sensor_msgs::Imu m;
  m.header.stamp = rosTimeNs(t_ns);
  m.header.frame_id = frame;
  m.angular_velocity.x = w.x();
  m.angular_velocity.y = w.y();
  m.angular_velocity.z = w.z();
  m.linear_acceleration.x = a.x();
  m.linear_acceleration.y = a.y();
  m.linear_acceleration.z = a.z();
  return m;
}

sensor_msgs::JointState jointMessage(TimeNs t_ns, const std::vector<std::string>& names,
                                     const std::vector<double>& velocities) {
  sensor_msgs::JointState m;
  m.header.stamp = rosTimeNs(t_ns);
  m.name = names;
  m.velocity = velocities;
  m.position.assign(names.size(), 0.0);
  return m;
}

const std::vector<std::string> kJointNames = {"front_left_wheel", "rear_left_wheel", "front_right_wheel",
                                              "rear_right_wheel"};

/// A bag with 3 IMU and 2 JointState messages, plus whatever `extra` writes.
std::string writeBag(const TempDir& dir, const std::string& name, rosbag::CompressionType compression,
                     const std::function<void(rosbag::Bag&)>& extra = {}) {
  const std::string path = (dir.path() / name).string();
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.setCompression(compression);
  for (int i = 0; i < 3; ++i) {
    const TimeNs t = 1'000'000'000 + i * 5'000'000;
    bag.write("/imu/data", rosTimeNs(t + 100), imuMessage(t, Vec3(0.1 * i, -0.2, 0.3), Vec3(0.01, 0.02 * i, 9.81)));
  }
  for (int i = 0; i < 2; ++i) {
    const TimeNs t = 1'000'000'000 + i * 20'000'000;
    bag.write("/joint_states", rosTimeNs(t + 100), jointMessage(t, kJointNames, {1.0, 3.0, 2.0 + i, 2.0 + i}));
  }
  if (extra) extra(bag);
  bag.close();
  return path;
}

BagImportOptions jackalOptions() {
  BagImportOptions o;
  o.wheel_radius = 0.1;
  return o;
}

std::vector<ImuSample> readImu(const std::filesystem::path& dir) { return Dataset(dir).openImu().readAll(); }
std::vector<WheelSample> readWheels(const std::filesystem::path& dir) { return Dataset(dir).openWheels().readAll(); }

std::string importError(const std::string& bag, const BagImportOptions& options, const std::filesystem::path& out) {
  try {
    importBag(bag, options, out);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("bag import: IMU values and stamps, JointState wheels averaged per side", "[bag]") {
  TempDir dir;
  const std::string bag = writeBag(dir, "a.bag", rosbag::compression::Uncompressed);
  const BagImportReport report = importBag(bag, jackalOptions(), dir.path() / "out");
  CHECK(report.topics.imu == "/imu/data");
  CHECK(report.topics.wheels == "/joint_states");
  CHECK(report.topics.camera.empty());
  CHECK(report.topics.gps.empty());

  const std::vector<ImuSample> imu = readImu(dir.path() / "out");
  REQUIRE(imu.size() == 3);
  for (int i = 0; i < 3; ++i) {
    CHECK(imu[i].t_ns == 1'000'000'000 + i * 5'000'000);  // header.stamp, not the bag time (+100 ns)
    CHECK(imu[i].w_m.x() == Approx(0.1 * i).margin(1e-15));
    CHECK(imu[i].w_m.y() == Approx(-0.2));
    CHECK(imu[i].w_m.z() == Approx(0.3));
    CHECK(imu[i].a_m.x() == Approx(0.01));
    CHECK(imu[i].a_m.y() == Approx(0.02 * i).margin(1e-15));
    CHECK(imu[i].a_m.z() == Approx(9.81));
  }
  const std::vector<WheelSample> wheels = readWheels(dir.path() / "out");
  REQUIRE(wheels.size() == 2);
  CHECK(wheels[0].t_ns == 1'000'000'000);
  CHECK(wheels[0].v_left == Approx(0.1 * (1.0 + 3.0) / 2));   // mean of front and rear left
  CHECK(wheels[0].v_right == Approx(0.1 * 2.0));
  CHECK(wheels[1].v_right == Approx(0.1 * 3.0));
  REQUIRE(report.streams.size() == 2);
  CHECK(report.streams[0].written == 3);
  CHECK(report.streams[1].written == 2);
}

TEST_CASE("bag import: bz2 and lz4 bags give the same dataset as an uncompressed one", "[bag]") {
  TempDir dir;
  const std::string plain = writeBag(dir, "plain.bag", rosbag::compression::Uncompressed);
  importBag(plain, jackalOptions(), dir.path() / "plain");
  for (const auto compression : {rosbag::compression::BZ2, rosbag::compression::LZ4}) {
    const std::string name = compression == rosbag::compression::BZ2 ? "bz2" : "lz4";
    const std::string bag = writeBag(dir, name + ".bag", compression);
    CHECK(dir.read(name + ".bag").find("compression=" + name) != std::string::npos);  // chunks really are
    importBag(bag, jackalOptions(), dir.path() / name);
    CHECK(dir.read(name + "/imu0/data.csv") == dir.read("plain/imu0/data.csv"));
    CHECK(dir.read(name + "/wheel0/data.csv") == dir.read("plain/wheel0/data.csv"));
    CHECK(readImu(dir.path() / name).size() == 3);
  }
}

TEST_CASE("bag import: the IMU is rotated into I when the message frame is not I", "[bag]") {
  TempDir dir;
  const std::string bag = writeBag(dir, "r.bag", rosbag::compression::Uncompressed, [](rosbag::Bag& b) {
    // A message in base_link: x forward, y left; here I = base_link turned by +90 deg about z.
    b.write("/imu/data", rosTime(2.0), imuMessage(2'000'000'000, Vec3(1, 2, 3), Vec3(4, 5, 6), "/base_link"));
  });
  BagImportOptions options = jackalOptions();
  options.imu_frame_id = "imu_link";
  SECTION("without a rotation it is an error naming both frames") {
    const std::string e = importError(bag, options, dir.path() / "out");
    CHECK_THAT(e, Catch::Contains("'base_link'") && Catch::Contains("'imu_link'") && Catch::Contains("R_I_M"));
  }
  SECTION("with R_I_M only the other frame's message is rotated") {
    // R_I_M = Rz(-90 deg): x_M (forward) is -y in I, y_M is x in I.
    options.R_I_M << 0, 1, 0, -1, 0, 0, 0, 0, 1;
    options.has_R_I_M = true;
    importBag(bag, options, dir.path() / "out");
    const std::vector<ImuSample> imu = readImu(dir.path() / "out");
    REQUIRE(imu.size() == 4);
    CHECK(imu[1].w_m.y() == Approx(-0.2));  // imu_link: as it was
    CHECK(imu[3].w_m.x() == Approx(2.0));
    CHECK(imu[3].w_m.y() == Approx(-1.0));
    CHECK(imu[3].w_m.z() == Approx(3.0));
    CHECK(imu[3].a_m.x() == Approx(5.0));
    CHECK(imu[3].a_m.y() == Approx(-4.0));
    CHECK(imu[3].a_m.z() == Approx(6.0));
  }
}

TEST_CASE("bag import: Odometry twist maps back to left/right through b_eff", "[bag]") {
  TempDir dir;
  const std::string bag = writeBag(dir, "o.bag", rosbag::compression::LZ4, [](rosbag::Bag& b) {
    nav_msgs::Odometry odom;
    odom.header.stamp = rosTime(1.5);
    odom.twist.twist.linear.x = 0.8;
    odom.twist.twist.angular.z = -0.4;
    b.write("/jackal_velocity_controller/odom", rosTime(1.5), odom);
  });
  BagImportOptions options;
  options.topics.wheels = "/jackal_velocity_controller/odom";
  SECTION("b_eff is required") {
    CHECK_THAT(importError(bag, options, dir.path() / "out"), Catch::Contains("effective track width"));
  }
  SECTION("b_eff from the multiplier and the robot's track width") {
    RobotConfig robot;
    robot.kinematics.track_width = 0.37559;
    options.track_width_multiplier = 1.5;
    applyRobotConfig(robot, options);
    const double b = 1.5 * 0.37559;
    CHECK(options.effective_track_width == Approx(b));
    importBag(bag, options, dir.path() / "out");
    const std::vector<WheelSample> wheels = readWheels(dir.path() / "out");
    REQUIRE(wheels.size() == 1);
    CHECK(wheels[0].t_ns == 1'500'000'000);
    CHECK(wheels[0].v_left == Approx(0.8 + 0.4 * b / 2));
    CHECK(wheels[0].v_right == Approx(0.8 - 0.4 * b / 2));
    CHECK((wheels[0].v_left + wheels[0].v_right) / 2 == Approx(0.8));              // v = (l + r)/2
    CHECK((wheels[0].v_right - wheels[0].v_left) / b == Approx(-0.4));             // w = (r - l)/b
  }
}

TEST_CASE("bag import: images round trip (raw encodings and compressed) into cam0", "[bag]") {
  TempDir dir;
  cv::Mat grey(4, 5, CV_8UC1);
  cv::Mat grey16(3, 2, CV_16UC1);
  for (int r = 0; r < grey.rows; ++r)
    for (int c = 0; c < grey.cols; ++c) grey.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(r * 40 + c * 7);
  for (int r = 0; r < grey16.rows; ++r)
    for (int c = 0; c < grey16.cols; ++c) grey16.at<std::uint16_t>(r, c) = static_cast<std::uint16_t>(1000 * r + 300 * c + 1);
  const std::string bag = writeBag(dir, "i.bag", rosbag::compression::BZ2, [&](rosbag::Bag& b) {
    sensor_msgs::Image mono;  // mono8 with 3 bytes of row padding
    mono.header.stamp = rosTime(1.1);
    mono.encoding = "mono8";
    mono.width = 5;
    mono.height = 4;
    mono.step = 8;
    mono.data.assign(32, 255);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 5; ++c) mono.data[static_cast<std::size_t>(r * 8 + c)] = grey.at<std::uint8_t>(r, c);
    b.write("/camera/image_raw", rosTime(1.1), mono);

    sensor_msgs::Image rgb;  // one red, one blue pixel
    rgb.header.stamp = rosTime(1.2);
    rgb.encoding = "rgb8";
    rgb.width = 2;
    rgb.height = 1;
    rgb.step = 6;
    rgb.data = {255, 0, 0, 0, 0, 255};
    b.write("/camera/image_raw", rosTime(1.2), rgb);

    sensor_msgs::Image deep;  // mono16, big-endian
    deep.header.stamp = rosTime(1.3);
    deep.encoding = "mono16";
    deep.is_bigendian = 1;
    deep.width = 2;
    deep.height = 3;
    deep.step = 4;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 2; ++c) {
        const std::uint16_t v = grey16.at<std::uint16_t>(r, c);
        deep.data.push_back(static_cast<std::uint8_t>(v >> 8));
        deep.data.push_back(static_cast<std::uint8_t>(v & 0xff));
      }
    b.write("/camera/image_raw", rosTime(1.3), deep);
  });
  importBag(bag, jackalOptions(), dir.path() / "out");
  Dataset data(dir.path() / "out");
  REQUIRE(data.has(DatasetFile::kImages));
  const std::vector<ImageEntry> images = data.openImages().readAll();
  REQUIRE(images.size() == 3);
  CHECK(images[0].t_ns == 1'100'000'000);
  CHECK(images[0].filename == "1100000000.png");
  const cv::Mat mono = cv::imread(data.layout().imagePath(images[0]).string(), cv::IMREAD_UNCHANGED);
  REQUIRE(mono.type() == CV_8UC1);
  CHECK(cv::norm(mono, grey, cv::NORM_INF) == 0.0);
  const cv::Mat bgr = cv::imread(data.layout().imagePath(images[1]).string(), cv::IMREAD_UNCHANGED);
  REQUIRE(bgr.type() == CV_8UC3);
  CHECK(bgr.at<cv::Vec3b>(0, 0) == cv::Vec3b(0, 0, 255));  // red, stored as BGR
  CHECK(bgr.at<cv::Vec3b>(0, 1) == cv::Vec3b(255, 0, 0));  // blue
  const cv::Mat deep = cv::imread(data.layout().imagePath(images[2]).string(), cv::IMREAD_UNCHANGED);
  REQUIRE(deep.type() == CV_16UC1);
  CHECK(cv::norm(deep, grey16, cv::NORM_INF) == 0.0);

  SECTION("a CompressedImage topic (PNG) decodes to the same pixels") {
    const std::string cbag = writeBag(dir, "c.bag", rosbag::compression::Uncompressed, [&](rosbag::Bag& b) {
      sensor_msgs::CompressedImage c;
      c.header.stamp = rosTime(1.4);
      c.format = "mono8; png compressed";
      REQUIRE(cv::imencode(".png", grey, c.data));
      b.write("/camera/image_raw/compressed", rosTime(1.4), c);
    });
    importBag(cbag, jackalOptions(), dir.path() / "c");
    Dataset c(dir.path() / "c");
    const std::vector<ImageEntry> entries = c.openImages().readAll();
    REQUIRE(entries.size() == 1);
    const cv::Mat back = cv::imread(c.layout().imagePath(entries[0]).string(), cv::IMREAD_UNCHANGED);
    REQUIRE(back.type() == CV_8UC1);
    CHECK(cv::norm(back, grey, cv::NORM_INF) == 0.0);
  }
}

TEST_CASE("bag import: image conversion rejects what it cannot store and demosaics Bayer", "[bag]") {
  const std::vector<std::uint8_t> data(12, 0);
  CHECK_THROWS_WITH(imageFromRaw("yuv422", 2, 2, 4, false, data.data(), data.size()),
                    Catch::Contains("unsupported image encoding 'yuv422'"));
  CHECK_THROWS_WITH(imageFromRaw("mono8", 4, 2, 3, false, data.data(), data.size()), Catch::Contains("step"));
  CHECK_THROWS_WITH(imageFromRaw("mono8", 4, 4, 4, false, data.data(), data.size()), Catch::Contains("bytes"));
  CHECK_THROWS_WITH(imageFromCompressed("jpeg", {1, 2, 3}), Catch::Contains("cannot decode"));
  // A red scene seen through an RGGB mosaic: only the R sites (even row, even column) are lit.
  std::vector<std::uint8_t> mosaic(8 * 8, 0);
  for (int r = 0; r < 8; r += 2)
    for (int c = 0; c < 8; c += 2) mosaic[static_cast<std::size_t>(r * 8 + c)] = 200;
  const cv::Mat bgr = imageFromRaw("bayer_rggb8", 8, 8, 8, false, mosaic.data(), mosaic.size());
  REQUIRE(bgr.type() == CV_8UC3);
  const cv::Vec3b centre = bgr.at<cv::Vec3b>(4, 4);
  CHECK(centre[2] == 200);  // red
  CHECK(centre[0] == 0);
  CHECK(centre[1] == 0);
}

TEST_CASE("bag import: NavSatFix to local ENU about the first fix, no-fix messages skipped", "[bag]") {
  TempDir dir;
  const double lat0 = 45.5, lon0 = -73.6, h0 = 50.0;
  // WGS84 radii of curvature at lat0: 100 m north / east as latitude / longitude steps.
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2 - f);
  const double s = std::sin(lat0 * M_PI / 180.0);
  const double N = a / std::sqrt(1 - e2 * s * s);
  const double M = a * (1 - e2) / std::pow(1 - e2 * s * s, 1.5);
  const double dlat = 100.0 / M * 180.0 / M_PI;
  const double dlon = 100.0 / (N * std::cos(lat0 * M_PI / 180.0)) * 180.0 / M_PI;
  auto fix = [](double t, double lat, double lon, double h, int status) {
    sensor_msgs::NavSatFix m;
    m.header.stamp = rosTime(t);
    m.latitude = lat;
    m.longitude = lon;
    m.altitude = h;
    m.status.status = static_cast<std::int8_t>(status);
    return m;
  };
  const std::string bag = writeBag(dir, "g.bag", rosbag::compression::Uncompressed, [&](rosbag::Bag& b) {
    b.write("/navsat/fix", rosTime(1.0), fix(1.0, 10.0, 10.0, 0.0, -1));  // no fix: not the origin
    b.write("/navsat/fix", rosTime(1.1), fix(1.1, lat0, lon0, h0, 0));
    b.write("/navsat/fix", rosTime(1.2), fix(1.2, lat0 + dlat, lon0, h0, 0));
    b.write("/navsat/fix", rosTime(1.3), fix(1.3, lat0, lon0 + dlon, h0 + 2.0, 2));
    b.write("/navsat/fix", rosTime(1.4), fix(1.4, 11.0, 11.0, 0.0, -1));
  });
  const BagImportReport report = importBag(bag, jackalOptions(), dir.path() / "out");
  const std::vector<GpsSample> gps = Dataset(dir.path() / "out").openGps().readAll();
  REQUIRE(gps.size() == 3);
  CHECK(gps[0].t_ns == 1'100'000'000);
  CHECK(gps[0].p_G.norm() == Approx(0.0).margin(1e-9));
  // North: x (east) ~0, y 100 m; the tangent plane drops below the sphere by d^2/2R.
  CHECK(gps[1].p_G.x() == Approx(0.0).margin(1e-6));
  CHECK(gps[1].p_G.y() == Approx(100.0).margin(5e-3));
  CHECK(gps[1].p_G.z() == Approx(-100.0 * 100.0 / (2 * M)).margin(2e-4));
  CHECK(gps[2].p_G.x() == Approx(100.0).margin(5e-3));
  CHECK(gps[2].p_G.y() == Approx(0.0).margin(5e-3));
  CHECK(gps[2].p_G.z() == Approx(2.0 - 100.0 * 100.0 / (2 * N)).margin(2e-4));
  REQUIRE(report.has_gps_origin);
  CHECK(report.origin_lat_deg == lat0);
  REQUIRE(report.streams.size() == 3);
  CHECK(report.streams[2].skipped == 2);
}

TEST_CASE("bag import: out-of-order messages are sorted, duplicates and zero stamps handled", "[bag]") {
  TempDir dir;
  const std::string bag = writeBag(dir, "s.bag", rosbag::compression::Uncompressed, [](rosbag::Bag& b) {
    // Recorded after the others but stamped between them, then a repeat of a stamp.
    b.write("/imu/data", rosTime(3.0), imuMessage(1'002'000'000, Vec3(7, 7, 7), Vec3(0, 0, 9.8)));
    b.write("/imu/data", rosTime(3.1), imuMessage(1'005'000'000, Vec3(8, 8, 8), Vec3(0, 0, 9.8)));
    // A zero header stamp: the bag time is used.
    b.write("/imu/data", rosTime(4.0), imuMessage(0, Vec3(9, 9, 9), Vec3(0, 0, 9.8)));
  });
  const BagImportReport report = importBag(bag, jackalOptions(), dir.path() / "out");
  const std::vector<ImuSample> imu = readImu(dir.path() / "out");
  REQUIRE(imu.size() == 5);
  CHECK(imu[0].t_ns == 1'000'000'000);
  CHECK(imu[1].t_ns == 1'002'000'000);
  CHECK(imu[1].w_m.x() == 7.0);
  CHECK(imu[2].t_ns == 1'005'000'000);
  CHECK(imu[2].w_m.x() == Approx(0.1));  // the first message of that stamp is kept
  CHECK(imu[3].t_ns == 1'010'000'000);
  CHECK(imu[4].t_ns == 4'000'000'000);
  CHECK(imu[4].w_m.x() == 9.0);
  const StreamReport& r = report.streams[0];
  CHECK(r.messages == 6);
  CHECK(r.out_of_order == 2);
  CHECK(r.duplicates == 1);
  CHECK(r.bag_time_stamps == 1);
  CHECK(r.largest_gap_ns == 4'000'000'000 - 1'010'000'000);
}

TEST_CASE("bag import: clear errors for a missing topic, a wrong type and a non-bag file", "[bag]") {
  TempDir dir;
  const std::string bag = writeBag(dir, "e.bag", rosbag::compression::Uncompressed);
  BagImportOptions options = jackalOptions();
  options.topics.imu = "/nope";
  std::string e = importError(bag, options, dir.path() / "out1");
  CHECK_THAT(e, Catch::StartsWith(bag) && Catch::Contains("'/nope'") && Catch::Contains("not in the bag") &&
                    Catch::Contains("/joint_states (sensor_msgs/JointState)"));
  CHECK_FALSE(std::filesystem::exists(dir.path() / "out1"));  // checked before anything is written

  options.topics.imu = "/joint_states";
  CHECK_THAT(importError(bag, options, dir.path() / "out2"), Catch::Contains("has type sensor_msgs/JointState"));

  options = BagImportOptions();  // JointState wheels without a radius
  CHECK_THAT(importError(bag, options, dir.path() / "out3"), Catch::Contains("wheel radius"));

  const std::string text = dir.write("notes.bag", "just some text\n").string();
  CHECK_THAT(importError(text, jackalOptions(), dir.path() / "out4"), Catch::Contains("not a ROS1 bag"));
  const std::string ros2 = dir.write("r2/metadata.yaml", "rosbag2_bagfile_information:\n").parent_path().string();
  CHECK_THAT(importError(ros2, jackalOptions(), dir.path() / "out5"), Catch::Contains("ROS2"));
  // A truncated bag: right magic, broken records.
  const std::string cut = dir.write("cut.bag", "#ROSBAG V2.0\n\x05\x00").string();
  CHECK_THAT(importError(cut, jackalOptions(), dir.path() / "out6"),
             Catch::StartsWith(cut) && Catch::Contains("byte 13: ") && Catch::Contains("the bag is damaged"));
  CHECK_THROWS_AS(listBagTopics((dir.path() / "missing.bag").string()), InputError);
}

TEST_CASE("bag import: topics are listed and detected by message type", "[bag]") {
  TempDir dir;
  const std::string bag = writeBag(dir, "l.bag", rosbag::compression::LZ4);
  const std::vector<TopicInfo> listed = listBagTopics(bag);
  REQUIRE(listed.size() == 2);
  CHECK(listed[0].topic == "/imu/data");
  CHECK(listed[0].type == "sensor_msgs/Imu");
  CHECK(listed[0].messages == 3);
  CHECK(listed[0].first_ns == 1'000'000'100);
  CHECK(listed[1].topic == "/joint_states");

  auto topic = [](const std::string& name, const std::string& type) { return TopicInfo{name, type, 10, 1, 2}; };
  const std::vector<TopicInfo> topics = {topic("/imu/data", msg_type::kImu),
                                         topic("/imu/data_raw", msg_type::kImu),
                                         topic("/odometry/filtered", msg_type::kOdometry),
                                         topic("/jackal_velocity_controller/odom", msg_type::kOdometry),
                                         topic("/camera/image_raw", msg_type::kImage),
                                         topic("/camera/image_raw/compressed", msg_type::kCompressedImage),
                                         topic("/navsat/fix", msg_type::kNavSatFix)};
  const TopicSelection s = selectTopics(topics, {}, "x.bag");
  CHECK(s.imu == "/imu/data_raw");  // the hint breaks the tie
  CHECK(s.wheels == "/jackal_velocity_controller/odom");
  CHECK(s.wheels_type == msg_type::kOdometry);
  CHECK(s.camera == "/camera/image_raw");
  CHECK(s.camera_type == msg_type::kImage);
  CHECK(s.gps == "/navsat/fix");

  std::vector<TopicInfo> with_joints = topics;
  with_joints.push_back(topic("/joint_states", msg_type::kJointState));
  CHECK(selectTopics(with_joints, {}, "x.bag").wheels == "/joint_states");  // JointState before Odometry

  BagTopicChoice skip;
  skip.camera = kNoTopic;
  skip.gps = kNoTopic;
  const TopicSelection none = selectTopics(topics, skip, "x.bag");
  CHECK(none.camera.empty());
  CHECK(none.gps.empty());

  const std::vector<TopicInfo> two_imus = {topic("/a/imu", msg_type::kImu), topic("/b/imu", msg_type::kImu),
                                           topic("/joint_states", msg_type::kJointState)};
  CHECK_THROWS_WITH(selectTopics(two_imus, {}, "x.bag"),
                    Catch::Contains("several sensor_msgs/Imu topics (/a/imu, /b/imu)") && Catch::Contains("--imu"));
  CHECK_THROWS_WITH(selectTopics({topic("/joint_states", msg_type::kJointState)}, {}, "x.bag"),
                    Catch::Contains("no sensor_msgs/Imu topic for imu0"));
}

TEST_CASE("bag import: wheel joints and track speeds", "[bag]") {
  const WheelJoints j = detectWheelJoints({"arm_left_joint", "front_left_wheel", "rear_left_wheel",
                                           "front_right_wheel", "Rear_Right_Wheel"});
  CHECK(j.left == std::vector<std::string>{"front_left_wheel", "rear_left_wheel"});
  CHECK(j.right == std::vector<std::string>{"front_right_wheel", "Rear_Right_Wheel"});
  CHECK_THROWS_WITH(detectWheelJoints({"joint1", "joint2"}), Catch::Contains("left_joints"));

  // Joints in another order than the config, one left joint absent from this message.
  const auto speeds = trackSpeedsFromJoints({"Rear_Right_Wheel", "front_left_wheel", "front_right_wheel"},
                                            {4.0, 2.0, 6.0}, j, 0.5);
  REQUIRE(speeds);
  CHECK(speeds->v_left == Approx(1.0));
  CHECK(speeds->v_right == Approx(0.5 * 5.0));
  CHECK_FALSE(trackSpeedsFromJoints({"front_left_wheel", "front_right_wheel"}, {}, j, 0.5));  // no velocities
  CHECK_FALSE(trackSpeedsFromJoints({"front_left_wheel"}, {1.0}, j, 0.5));                   // no right joint
  CHECK_FALSE(trackSpeedsFromJoints({"front_left_wheel", "front_right_wheel"}, {1.0, NAN}, j, 0.5));

  const TrackSpeeds t = trackSpeedsFromTwist(1.0, 0.5, 0.8);
  CHECK(t.v_left == Approx(0.8));
  CHECK(t.v_right == Approx(1.2));
}

TEST_CASE("bag import: the bag-import YAML is read strictly", "[bag]") {
  TempDir dir;
  const std::string good = dir.write("good.yaml",
                                     "topics:\n  imu: /imu/data\n  camera: none\n"
                                     "imu:\n  frame_id: imu_link\n  R_I_M: [[0, 1, 0], [-1, 0, 0], [0, 0, 1]]\n"
                                     "wheels:\n  left_joints: [front_left_wheel, rear_left_wheel]\n"
                                     "  right_joints: front_right_wheel, rear_right_wheel\n"
                                     "  track_width_multiplier: 1.875\n"
                                     "time:\n  stamp: bag\n")
                               .string();
  const BagImportOptions o = loadBagImportOptions(good);
  CHECK(o.topics.imu == "/imu/data");
  CHECK(o.topics.camera == kNoTopic);
  CHECK(o.imu_frame_id == "imu_link");
  CHECK(o.has_R_I_M);
  CHECK(o.R_I_M(0, 1) == 1.0);
  CHECK(o.left_joints == std::vector<std::string>{"front_left_wheel", "rear_left_wheel"});
  CHECK(o.right_joints == std::vector<std::string>{"front_right_wheel", "rear_right_wheel"});
  CHECK(o.track_width_multiplier == 1.875);
  CHECK(o.stamp == StampSource::kBag);

  const std::string typo = dir.write("typo.yaml", "wheels:\n  wheel_radus: 0.1\n").string();
  CHECK_THROWS_WITH(loadBagImportOptions(typo), Catch::Contains("typo.yaml:2") && Catch::Contains("wheel_radus"));
  const std::string reflect = dir.write("refl.yaml", "imu:\n  R_I_M: [[1, 0, 0], [0, 1, 0], [0, 0, -1]]\n").string();
  CHECK_THROWS_WITH(loadBagImportOptions(reflect), Catch::Contains("imu.R_I_M") && Catch::Contains("reflection"));
}

#endif  // SKIDVIO_HAVE_ROSBAG
