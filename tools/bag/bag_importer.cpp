#include "tools/bag/bag_importer.h"

#include <GeographicLib/LocalCartesian.hpp>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/NavSatFix.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <unordered_set>

#include "core/dataset.h"
#include "core/error.h"
#include "tools/bag/bag_message_reader.h"
#include "tools/bag/message_conversion.h"

namespace skidvio::bag {

namespace {

/// A WGS84 fix before the ENU conversion (which needs the first fix in time order).
struct GeodeticFix {
  TimeNs t_ns = 0;
  double lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0;
};

/// Samples of one stream in bag order, sorted and de-duplicated at the end.
template <class Sample>
class StreamBuffer {
 public:
  void add(const Sample& s, StreamReport& report) {
    if (!samples_.empty() && s.t_ns < max_t_ns_) ++report.out_of_order;
    max_t_ns_ = std::max(max_t_ns_, s.t_ns);
    samples_.push_back(s);
  }

  /// Sorts by stamp (stable: equal stamps keep bag order), drops repeated
  /// stamps (the first one stays) and hands every sample to `write`.
  template <class Write>
  void flush(StreamReport& report, Write write) {
    std::stable_sort(samples_.begin(), samples_.end(),
                     [](const Sample& a, const Sample& b) { return a.t_ns < b.t_ns; });
    std::optional<TimeNs> previous;
    for (const Sample& s : samples_) {
      if (previous && s.t_ns == *previous) {
        ++report.duplicates;
        continue;
      }
      if (previous) report.largest_gap_ns = std::max(report.largest_gap_ns, s.t_ns - *previous);
      else report.first_ns = s.t_ns;
      report.last_ns = s.t_ns;
      write(s);
      ++report.written;
      previous = s.t_ns;
    }
    samples_.clear();
  }

  bool empty() const { return samples_.empty(); }
  const Sample& front() const { return samples_.front(); }

 private:
  std::vector<Sample> samples_;
  TimeNs max_t_ns_ = std::numeric_limits<TimeNs>::min();
};

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

class Importer {
 public:
  Importer(const std::string& bag_path, const BagImportOptions& options)
      : path_(bag_path), options_(options), imu_convert_(options), wheel_convert_(options) {}

  BagImportReport run(const std::filesystem::path& out_dir);

 private:
  TimeNs stamp(const ros::Time& header_stamp, const rosbag::MessageInstance& m, StreamReport& r) const {
    bool zero = false;
    const TimeNs t = messageStamp(header_stamp, static_cast<TimeNs>(m.getTime().toNSec()), options_.stamp, &zero);
    if (zero) ++r.bag_time_stamps;
    return t;
  }
  InputError error(const StreamReport& r, const std::string& problem) const {
    return InputError(path_, r.stream + " (" + r.topic + "): " + problem);
  }

  void checkOptions(const TopicSelection& s) const;
  template <class Msg, class Converter, class Sample>
  void take(const rosbag::MessageInstance& m, Converter& convert, StreamBuffer<Sample>& buffer, StreamReport& report);
  void onImage(const rosbag::MessageInstance& m, DatasetWriter& out);
  void onGps(const rosbag::MessageInstance& m);

  std::string path_;
  BagImportOptions options_;
  static StreamReport named(const char* stream) {
    StreamReport r;
    r.stream = stream;
    return r;
  }

  StreamReport imu_report_ = named("imu0"), wheel_report_ = named("wheel0"), cam_report_ = named("cam0"),
               gps_report_ = named("gps0");
  StreamBuffer<ImuSample> imu_;
  StreamBuffer<WheelSample> wheels_;
  StreamBuffer<ImageEntry> images_;
  StreamBuffer<GeodeticFix> fixes_;
  ImuConverter imu_convert_;
  WheelConverter wheel_convert_;
  std::size_t gps_no_fix_ = 0, gps_invalid_ = 0;
  std::unordered_set<TimeNs> image_stamps_;
};

void Importer::checkOptions(const TopicSelection& s) const {
  const std::string missing = missingWheelOptions(s.wheels_type, s.wheels, options_);
  if (!missing.empty()) throw InputError(path_, missing);
}

// One motion message: read as Msg (a damaged one is an error naming the
// stream and the message), converted, buffered, or counted as skipped.
template <class Msg, class Converter, class Sample>
void Importer::take(const rosbag::MessageInstance& m, Converter& convert, StreamBuffer<Sample>& buffer,
                    StreamReport& report) {
  ++report.messages;
  std::optional<Sample> s;
  try {
    const Msg msg = readBagMessage<Msg>(m);
    s = convert.convert(msg, stamp(msg.header.stamp, m, report));
  } catch (const std::invalid_argument& e) {
    throw error(report, "message " + std::to_string(report.messages) + ": " + e.what());
  }
  if (s) buffer.add(*s, report);
  else ++report.skipped;
}

void Importer::onImage(const rosbag::MessageInstance& m, DatasetWriter& out) {
  ++cam_report_.messages;
  cv::Mat image;
  TimeNs t_ns = 0;
  try {
    if (m.getDataType() == msg_type::kImage) {
      const auto raw = readBagMessage<sensor_msgs::Image>(m);
      t_ns = stamp(raw.header.stamp, m, cam_report_);
      image = imageFromMessage(raw);
    } else {
      const auto c = readBagMessage<sensor_msgs::CompressedImage>(m);
      t_ns = stamp(c.header.stamp, m, cam_report_);
      image = imageFromMessage(c);
    }
  } catch (const std::invalid_argument& e) {
    throw error(cam_report_, "message " + std::to_string(cam_report_.messages) + ": " + e.what());
  }
  if (!image_stamps_.insert(t_ns).second) {  // the PNG of this stamp exists: keep the first
    ++cam_report_.duplicates;
    return;
  }
  const ImageEntry entry{t_ns, std::to_string(t_ns) + ".png"};
  const std::filesystem::path file = out.layout().imagePath(entry);
  if (!cv::imwrite(file.string(), image)) throw std::runtime_error("cannot write " + file.string());
  images_.add(entry, cam_report_);
}

void Importer::onGps(const rosbag::MessageInstance& m) {
  ++gps_report_.messages;
  sensor_msgs::NavSatFix msg;
  try {
    msg = readBagMessage<sensor_msgs::NavSatFix>(m);
  } catch (const std::invalid_argument& e) {
    throw error(gps_report_, "message " + std::to_string(gps_report_.messages) + ": " + e.what());
  }
  if (msg.status.status < sensor_msgs::NavSatStatus::STATUS_FIX) {
    ++gps_no_fix_;
    ++gps_report_.skipped;
    return;
  }
  if (!std::isfinite(msg.latitude) || !std::isfinite(msg.longitude) || !std::isfinite(msg.altitude) ||
      std::abs(msg.latitude) > 90.0 || std::abs(msg.longitude) > 180.0) {
    ++gps_invalid_;
    ++gps_report_.skipped;
    return;
  }
  fixes_.add({stamp(msg.header.stamp, m, gps_report_), msg.latitude, msg.longitude, msg.altitude}, gps_report_);
}

BagImportReport Importer::run(const std::filesystem::path& out_dir) {
  BagImportReport report;
  const std::vector<TopicInfo> topics = listBagTopics(path_);
  report.topics = selectTopics(topics, options_.topics, path_);
  const TopicSelection& s = report.topics;
  checkOptions(s);
  imu_report_.topic = s.imu;
  imu_report_.type = msg_type::kImu;
  wheel_report_.topic = s.wheels;
  wheel_report_.type = s.wheels_type;
  cam_report_.topic = s.camera;
  cam_report_.type = s.camera_type;
  gps_report_.topic = s.gps;
  gps_report_.type = msg_type::kNavSatFix;

  DatasetWriter out(out_dir);
  if (!s.camera.empty()) out.images();  // creates cam0/data/ for the PNG files
  try {
    rosbag::Bag bag(path_, rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery(s.selected()));
    for (const rosbag::MessageInstance& m : view) {
      const std::string& topic = m.getTopic();
      if (topic == s.imu) take<sensor_msgs::Imu>(m, imu_convert_, imu_, imu_report_);
      else if (topic == s.wheels && s.wheels_type == msg_type::kJointState)
        take<sensor_msgs::JointState>(m, wheel_convert_, wheels_, wheel_report_);
      else if (topic == s.wheels) take<nav_msgs::Odometry>(m, wheel_convert_, wheels_, wheel_report_);
      else if (topic == s.camera) onImage(m, out);
      else if (topic == s.gps) onGps(m);
    }
  } catch (const rosbag::BagException& e) {
    throw InputError(path_, std::string("cannot read the ROS1 bag: ") + e.what());
  }

  imu_.flush(imu_report_, [&](const ImuSample& x) { out.imu().write(x); });
  wheels_.flush(wheel_report_, [&](const WheelSample& x) { out.wheels().write(x); });
  if (!s.camera.empty()) images_.flush(cam_report_, [&](const ImageEntry& x) { out.images().write(x); });
  if (!s.gps.empty() && !fixes_.empty()) {
    // Sorted first, so the origin is the earliest valid fix.
    std::optional<GeographicLib::LocalCartesian> enu;
    fixes_.flush(gps_report_, [&](const GeodeticFix& f) {
      if (!enu) {
        enu.emplace(f.lat_deg, f.lon_deg, f.height_m, GeographicLib::Geocentric::WGS84());
        report.has_gps_origin = true;
        report.origin_lat_deg = f.lat_deg;
        report.origin_lon_deg = f.lon_deg;
        report.origin_height_m = f.height_m;
      }
      GpsSample g;
      g.t_ns = f.t_ns;
      enu->Forward(f.lat_deg, f.lon_deg, f.height_m, g.p_G.x(), g.p_G.y(), g.p_G.z());
      out.gps().write(g);
    });
  }
  out.close();

  if (!imu_convert_.framesSeen().empty()) {
    std::vector<std::string> frames;
    for (const std::string& f : imu_convert_.framesSeen()) frames.push_back(f.empty() ? "(empty)" : f);
    std::string note = "message frames: " + joined(frames);
    if (imu_convert_.rotated() > 0) note += "; " + std::to_string(imu_convert_.rotated()) + " rotated by R_I_M";
    imu_report_.notes.push_back(note);
  }
  if (imu_convert_.withoutData() > 0)
    imu_report_.notes.push_back(std::to_string(imu_convert_.withoutData()) + " without angular velocity or acceleration");
  if (const std::optional<WheelJoints>& joints = wheel_convert_.joints())
    wheel_report_.notes.push_back("left joints: " + joined(joints->left) + "; right joints: " + joined(joints->right) +
                                  "; radius " + std::to_string(options_.wheel_radius) + " m");
  if (s.wheels_type == msg_type::kOdometry)
    wheel_report_.notes.push_back("effective track width " + std::to_string(options_.effective_track_width) + " m");
  if (wheel_convert_.unusable() > 0)
    wheel_report_.notes.push_back(std::to_string(wheel_convert_.unusable()) + " without usable wheel velocities");
  if (gps_no_fix_ > 0) gps_report_.notes.push_back(std::to_string(gps_no_fix_) + " without a fix (status < 0)");
  if (gps_invalid_ > 0) gps_report_.notes.push_back(std::to_string(gps_invalid_) + " with invalid coordinates");

  if (imu_report_.written == 0) throw error(imu_report_, "no usable IMU sample");
  if (wheel_report_.written == 0) throw error(wheel_report_, "no usable wheel sample");
  report.streams.push_back(imu_report_);
  report.streams.push_back(wheel_report_);
  if (!s.camera.empty()) report.streams.push_back(cam_report_);
  if (!s.gps.empty()) report.streams.push_back(gps_report_);
  return report;
}

}  // namespace

BagImportReport importBag(const std::string& bag_path, const BagImportOptions& options,
                          const std::filesystem::path& out_dir) {
  Importer importer(bag_path, options);
  return importer.run(out_dir);
}

}  // namespace skidvio::bag
