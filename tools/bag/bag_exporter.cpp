#include "tools/bag/bag_exporter.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "core/dataset.h"
#include "core/error.h"

namespace skidvio::bag {
namespace {

ros::Time rosTime(TimeNs t_ns) {  // t_ns > 0
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(t_ns));
  return t;
}

std::vector<std::uint8_t> fileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open image file");
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The PNG as the raw message that stores the same pixels.
sensor_msgs::Image rawImage(const std::filesystem::path& path) {
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) throw InputError(path.string(), "cannot decode image");
  sensor_msgs::Image m;
  switch (image.type()) {
    case CV_8UC1: m.encoding = "mono8"; break;
    case CV_16UC1: m.encoding = "mono16"; break;
    case CV_8UC3: m.encoding = "bgr8"; break;
    case CV_8UC4: m.encoding = "bgra8"; break;
    default: throw InputError(path.string(), "image type not exportable (8-bit grey, BGR, BGRA or 16-bit grey)");
  }
  m.width = static_cast<std::uint32_t>(image.cols);
  m.height = static_cast<std::uint32_t>(image.rows);
  m.step = static_cast<std::uint32_t>(image.cols * image.elemSize());
  m.is_bigendian = 0;  // OpenCV's 16-bit pixels are host order: little endian here
  m.data.resize(static_cast<std::size_t>(m.step) * m.height);
  for (int r = 0; r < image.rows; ++r)
    std::memcpy(&m.data[static_cast<std::size_t>(r) * m.step], image.ptr(r), m.step);
  return m;
}

sensor_msgs::Imu imuMessage(const ImuSample& s) {
  sensor_msgs::Imu m;
  m.orientation_covariance[0] = -1.0;  // no orientation: the filter ignores it
  m.angular_velocity.x = s.w_m.x();
  m.angular_velocity.y = s.w_m.y();
  m.angular_velocity.z = s.w_m.z();
  m.linear_acceleration.x = s.a_m.x();
  m.linear_acceleration.y = s.a_m.y();
  m.linear_acceleration.z = s.a_m.z();
  return m;
}

// The body twist a diff-drive controller computes from the track speeds.
nav_msgs::Odometry odometryMessage(const WheelSample& s, double effective_track_width) {
  nav_msgs::Odometry m;
  m.child_frame_id = "base_link";
  m.twist.twist.linear.x = 0.5 * (s.v_left + s.v_right);
  m.twist.twist.angular.z = (s.v_right - s.v_left) / effective_track_width;
  return m;
}

sensor_msgs::JointState jointStateMessage(const WheelSample& s, const BagExportOptions& o) {
  sensor_msgs::JointState m;
  for (const std::string& j : o.left_joints) {
    m.name.push_back(j);
    m.velocity.push_back(s.v_left / o.wheel_radius);
  }
  for (const std::string& j : o.right_joints) {
    m.name.push_back(j);
    m.velocity.push_back(s.v_right / o.wheel_radius);
  }
  m.position.assign(m.name.size(), 0.0);
  return m;
}

// One message to write: its record time and what it is.
struct Entry {
  TimeNs record_ns;
  int stream;  ///< 0 IMU, 1 wheels, 2 camera (the order at equal record times)
  std::size_t index;
};

}  // namespace

BagExportReport exportBag(const std::filesystem::path& dataset_dir, const BagExportOptions& o,
                          const std::string& bag_path) {
  if (o.imu_delay_ns < 0 || o.wheel_delay_ns < 0 || o.camera_delay_ns < 0)
    throw std::invalid_argument("export-bag: delays must not be negative");
  if (!o.wheels_as_odometry && !(o.wheel_radius > 0.0))
    throw std::invalid_argument("export-bag: JointState wheels need the wheel radius (kinematics.wheel_radius)");
  if (o.wheels_as_odometry && !(o.effective_track_width > 0.0))
    throw std::invalid_argument("export-bag: Odometry wheels need the effective track width");
  if (o.left_joints.empty() || o.right_joints.empty())
    throw std::invalid_argument("export-bag: give a joint name for each side");

  const Dataset dataset(dataset_dir);
  const std::vector<ImuSample> imu = dataset.openImu().readAll();
  const std::vector<WheelSample> wheels = dataset.openWheels().readAll();
  std::vector<ImageEntry> images;
  if (!o.camera_topic.empty() && dataset.has(DatasetFile::kImages)) images = dataset.openImages().readAll();

  for (const TimeNs first : {imu.empty() ? TimeNs{1} : imu.front().t_ns, wheels.empty() ? TimeNs{1} : wheels.front().t_ns,
                            images.empty() ? TimeNs{1} : images.front().t_ns})
    if (first + o.time_shift_ns <= 0)
      throw std::invalid_argument("export-bag: a stamp of " + std::to_string(first + o.time_shift_ns) +
                                  " ns: ROS reads a zero stamp as unset; shift the stamps (--time-shift-s)");
  std::vector<Entry> entries;
  entries.reserve(imu.size() + wheels.size() + images.size());
  for (std::size_t i = 0; i < imu.size(); ++i) entries.push_back({imu[i].t_ns + o.imu_delay_ns, 0, i});
  for (std::size_t i = 0; i < wheels.size(); ++i) entries.push_back({wheels[i].t_ns + o.wheel_delay_ns, 1, i});
  for (std::size_t i = 0; i < images.size(); ++i) entries.push_back({images[i].t_ns + o.camera_delay_ns, 2, i});
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.record_ns < b.record_ns || (a.record_ns == b.record_ns && a.stream < b.stream);
  });

  BagExportReport report;
  std::uint32_t seq[3] = {0, 0, 0};
  auto header = [&](int stream, TimeNs t_ns, const std::string& frame) {
    std_msgs::Header h;
    h.seq = seq[stream]++;
    h.stamp = rosTime(t_ns + o.time_shift_ns);
    h.frame_id = frame;
    return h;
  };
  try {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    for (const Entry& e : entries) {
      const ros::Time record = rosTime(e.record_ns + o.time_shift_ns);
      if (e.stream == 0) {
        sensor_msgs::Imu m = imuMessage(imu[e.index]);
        m.header = header(0, imu[e.index].t_ns, o.imu_frame);
        bag.write(o.imu_topic, record, m);
        ++report.imu;
      } else if (e.stream == 1) {
        const WheelSample& s = wheels[e.index];
        if (o.wheels_as_odometry) {
          nav_msgs::Odometry m = odometryMessage(s, o.effective_track_width);
          m.header = header(1, s.t_ns, "odom");
          bag.write(o.wheels_topic, record, m);
        } else {
          sensor_msgs::JointState m = jointStateMessage(s, o);
          m.header = header(1, s.t_ns, "");
          bag.write(o.wheels_topic, record, m);
        }
        ++report.wheels;
      } else {
        const ImageEntry& entry = images[e.index];
        const std::filesystem::path file = dataset.layout().imagePath(entry);
        if (o.compressed_images) {
          sensor_msgs::CompressedImage m;
          m.header = header(2, entry.t_ns, "camera");
          m.format = "png";
          m.data = fileBytes(file);
          bag.write(o.camera_topic, record, m);
        } else {
          sensor_msgs::Image m = rawImage(file);
          m.header = header(2, entry.t_ns, "camera");
          bag.write(o.camera_topic, record, m);
        }
        ++report.images;
      }
    }
    bag.close();
  } catch (const rosbag::BagException& e) {
    throw InputError(bag_path, std::string("cannot write the ROS1 bag: ") + e.what());
  }
  return report;
}

}  // namespace skidvio::bag
