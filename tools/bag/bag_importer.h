#pragma once
/// Converts a ROS1 bag into a dataset folder (DESIGN.md section 10) through
/// DatasetWriter; docs/bag_import.md describes every rule.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "core/types.h"
#include "tools/bag/bag_import_options.h"
#include "tools/bag/bag_topics.h"

namespace skidvio::bag {

/// What happened to one dataset stream.
struct StreamReport {
  std::string stream;  ///< "imu0", "wheel0", "cam0", "gps0"
  std::string topic;
  std::string type;
  std::size_t messages = 0;      ///< read from the bag
  std::size_t written = 0;       ///< samples in the dataset file
  std::size_t skipped = 0;       ///< unusable messages (see notes)
  std::size_t out_of_order = 0;  ///< messages stamped before an earlier one of the topic (sorted back)
  std::size_t duplicates = 0;    ///< dropped: same stamp as a kept one
  std::size_t bag_time_stamps = 0;  ///< header.stamp was zero: bag record time used
  TimeNs first_ns = 0;
  TimeNs last_ns = 0;
  TimeNs largest_gap_ns = 0;     ///< between consecutive written samples
  std::vector<std::string> notes;
};

struct BagImportReport {
  TopicSelection topics;
  std::vector<StreamReport> streams;
  /// gps0 origin (first valid fix): WGS84 latitude, longitude (deg), height (m).
  bool has_gps_origin = false;
  double origin_lat_deg = 0.0, origin_lon_deg = 0.0, origin_height_m = 0.0;
};

/// Reads the bag once and writes out_dir (which should be new or empty):
///   imu0   <- sensor_msgs/Imu, rotated by R_I_M into I (BagImportOptions)
///   wheel0 <- sensor_msgs/JointState (mean joint rate x wheel radius per side)
///             or nav_msgs/Odometry (l, r = v -/+ w b_eff / 2)
///   cam0   <- sensor_msgs/Image or CompressedImage, PNG files <t_ns>.png
///   gps0   <- sensor_msgs/NavSatFix, local ENU (x east, y north, z up, m)
///             about the first valid fix (GeographicLib::LocalCartesian, WGS84);
///             fixes with status < 0 or non-finite coordinates are skipped.
/// Each sample is stamped with header.stamp (the bag time when that is zero,
/// or always with StampSource::kBag); each stream is sorted by stamp and
/// exact duplicate stamps keep the first message. Throws InputError naming
/// the bag for a file that is not a ROS1 bag, a missing or mistyped topic,
/// options the chosen topics need but lack (wheel radius, b_eff, IMU
/// rotation), an image that cannot be converted, or a required stream
/// without usable samples.
BagImportReport importBag(const std::string& bag_path, const BagImportOptions& options,
                          const std::filesystem::path& out_dir);

}  // namespace skidvio::bag
