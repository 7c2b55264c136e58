#pragma once
/// An ASL/EuRoC-style dataset folder (DESIGN.md section 10,
/// docs/dataset_format.md): finding its files, opening their readers, and
/// writing a new one.
///
///   <root>/imu0/data.csv          required
///   <root>/wheel0/data.csv        required
///   <root>/cam0/data.csv          optional, images in <root>/cam0/data/
///   <root>/cam0/tracks.csv        optional, pre-tracked features
///   <root>/groundtruth/data.csv   optional, T_G_O
///   <root>/gps0/data.csv          optional, p_G_O
///   <root>/truth/xi.csv           optional, true xi over time (simulator)
#include <array>
#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

#include "core/sensor_files.h"
#include "core/timestamp_policy.h"
#include "core/tracks_file.h"
#include "core/xi_file.h"

namespace skidvio {

enum class DatasetFile { kImu, kWheels, kImages, kTracks, kGroundtruth, kGps, kXiTruth };

constexpr std::array<DatasetFile, 7> kAllDatasetFiles = {
    DatasetFile::kImu,         DatasetFile::kWheels, DatasetFile::kImages, DatasetFile::kTracks,
    DatasetFile::kGroundtruth, DatasetFile::kGps,    DatasetFile::kXiTruth};

/// The file's path relative to the dataset root, e.g. "imu0/data.csv".
const char* datasetFileName(DatasetFile file);

/// imu0 and wheel0 are required; every other file is optional.
bool isRequired(DatasetFile file);

/// Where each file of a dataset lives.
struct DatasetLayout {
  explicit DatasetLayout(std::filesystem::path root_dir) : root(std::move(root_dir)) {}

  std::filesystem::path path(DatasetFile file) const { return root / datasetFileName(file); }
  /// Folder of the images listed in cam0/data.csv.
  std::filesystem::path imageDir() const { return root / "cam0" / "data"; }
  std::filesystem::path imagePath(const ImageEntry& image) const { return imageDir() / image.filename; }

  std::filesystem::path root;
};

/// An existing dataset. Opening checks that the folder and the required files
/// exist (InputError naming the missing path); each open*() returns a fresh
/// streaming reader over one file, which checks the header at once and every
/// row as it is read, under the dataset's TimestampPolicy.
class Dataset {
 public:
  explicit Dataset(const std::filesystem::path& root, TimestampPolicy policy = TimestampPolicy::kDropAndWarn);

  const DatasetLayout& layout() const { return layout_; }
  TimestampPolicy policy() const { return policy_; }

  /// Whether the file exists (always true for the required ones).
  bool has(DatasetFile file) const { return present_[static_cast<std::size_t>(file)]; }

  ImuReader openImu() const;
  WheelReader openWheels() const;
  /// The optional readers throw InputError naming the path when the file is absent.
  ImageListReader openImages() const;
  TracksReader openTracks() const;
  GroundtruthReader openGroundtruth() const;
  GpsReader openGps() const;
  XiReader openXiTruth() const;

 private:
  void requireOptional(DatasetFile file) const;

  DatasetLayout layout_;
  TimestampPolicy policy_;
  std::array<bool, kAllDatasetFiles.size()> present_{};
};

/// Writes a dataset folder. The folder, imu0/data.csv and wheel0/data.csv are
/// created at construction; each optional file (and its folder) on the first
/// call of its accessor, so a dataset has exactly the files that were used.
/// Existing files of those names are overwritten; other files are left alone,
/// so write into a new or empty folder to avoid stale optional files.
///
///   DatasetWriter out(dir);
///   out.imu().write(imu_sample);        // ImuSample
///   out.wheels().write(wheel_sample);   // WheelSample
///   out.tracks().write(feature_frame);  // FeatureFrame
///   out.groundtruth().write(pose);      // StampedPose, T_G_O
///   out.gps().write(gps_sample);        // GpsSample
///   out.xiTruth().write(stamped_xi);    // StampedXi without sigma
///   out.images().write(image_entry);    // cam0/data.csv; the image itself goes to
///                                       // out.layout().imagePath(image_entry)
///   out.close();                        // throws if anything failed to be written
///
/// Every writer requires strictly increasing timestamps (std::invalid_argument).
class DatasetWriter {
 public:
  explicit DatasetWriter(const std::filesystem::path& root);

  const DatasetLayout& layout() const { return layout_; }

  ImuWriter& imu() { return imu_; }
  WheelWriter& wheels() { return wheels_; }
  /// cam0/data.csv; also creates cam0/data/ for the image files.
  ImageListWriter& images();
  TracksWriter& tracks();
  GroundtruthWriter& groundtruth();
  GpsWriter& gps();
  XiWriter& xiTruth();

  /// Flushes and closes every file; std::runtime_error naming the file on failure.
  void close();

 private:
  DatasetLayout layout_;
  ImuWriter imu_;
  WheelWriter wheels_;
  std::optional<ImageListWriter> images_;
  std::optional<TracksWriter> tracks_;
  std::optional<GroundtruthWriter> groundtruth_;
  std::optional<GpsWriter> gps_;
  std::optional<XiWriter> xi_truth_;
};

}  // namespace skidvio
