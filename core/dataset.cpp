#include "core/dataset.h"

#include <stdexcept>
#include <string>
#include <system_error>

#include "core/error.h"

namespace skidvio {
namespace {

/// Creates the parent folder of path; returns path.
std::filesystem::path makeParent(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) throw std::runtime_error(path.parent_path().string() + ": cannot create folder: " + ec.message());
  return path;
}

}  // namespace

const char* datasetFileName(DatasetFile file) {
  switch (file) {
    case DatasetFile::kImu:
      return "imu0/data.csv";
    case DatasetFile::kWheels:
      return "wheel0/data.csv";
    case DatasetFile::kImages:
      return "cam0/data.csv";
    case DatasetFile::kTracks:
      return "cam0/tracks.csv";
    case DatasetFile::kGroundtruth:
      return "groundtruth/data.csv";
    case DatasetFile::kGps:
      return "gps0/data.csv";
    case DatasetFile::kXiTruth:
      return "truth/xi.csv";
  }
  return "";
}

bool isRequired(DatasetFile file) { return file == DatasetFile::kImu || file == DatasetFile::kWheels; }

// ---------------------------------------------------------------- Dataset

Dataset::Dataset(const std::filesystem::path& root, TimestampPolicy policy) : layout_(root), policy_(policy) {
  std::error_code ec;
  if (!std::filesystem::is_directory(root, ec)) {
    throw InputError(root.string(), "expected a dataset folder, got no such folder");
  }
  for (DatasetFile file : kAllDatasetFiles) {
    const std::filesystem::path path = layout_.path(file);
    const bool present = std::filesystem::is_regular_file(path, ec);
    present_[static_cast<std::size_t>(file)] = present;
    if (isRequired(file) && !present) {
      throw InputError(path.string(),
                       "expected this required file, got none (a dataset needs imu0/data.csv and "
                       "wheel0/data.csv)");
    }
  }
}

void Dataset::requireOptional(DatasetFile file) const {
  if (!has(file)) throw InputError(layout_.path(file).string(), "expected this file, got none");
}

ImuReader Dataset::openImu() const { return ImuReader(layout_.path(DatasetFile::kImu), policy_); }

WheelReader Dataset::openWheels() const { return WheelReader(layout_.path(DatasetFile::kWheels), policy_); }

ImageListReader Dataset::openImages() const {
  requireOptional(DatasetFile::kImages);
  return ImageListReader(layout_.path(DatasetFile::kImages), policy_);
}

TracksReader Dataset::openTracks() const {
  requireOptional(DatasetFile::kTracks);
  return TracksReader(layout_.path(DatasetFile::kTracks), policy_);
}

GroundtruthReader Dataset::openGroundtruth() const {
  requireOptional(DatasetFile::kGroundtruth);
  return GroundtruthReader(layout_.path(DatasetFile::kGroundtruth), policy_);
}

GpsReader Dataset::openGps() const {
  requireOptional(DatasetFile::kGps);
  return GpsReader(layout_.path(DatasetFile::kGps), policy_);
}

XiReader Dataset::openXiTruth() const {
  requireOptional(DatasetFile::kXiTruth);
  return XiReader(layout_.path(DatasetFile::kXiTruth), policy_);
}

// ---------------------------------------------------------- DatasetWriter

DatasetWriter::DatasetWriter(const std::filesystem::path& root)
    : layout_(root),
      imu_(makeParent(layout_.path(DatasetFile::kImu))),
      wheels_(makeParent(layout_.path(DatasetFile::kWheels))) {}

ImageListWriter& DatasetWriter::images() {
  if (!images_) {
    std::error_code ec;
    std::filesystem::create_directories(layout_.imageDir(), ec);
    if (ec) throw std::runtime_error(layout_.imageDir().string() + ": cannot create folder: " + ec.message());
    images_.emplace(layout_.path(DatasetFile::kImages));
  }
  return *images_;
}

TracksWriter& DatasetWriter::tracks() {
  if (!tracks_) tracks_.emplace(makeParent(layout_.path(DatasetFile::kTracks)));
  return *tracks_;
}

GroundtruthWriter& DatasetWriter::groundtruth() {
  if (!groundtruth_) groundtruth_.emplace(makeParent(layout_.path(DatasetFile::kGroundtruth)));
  return *groundtruth_;
}

GpsWriter& DatasetWriter::gps() {
  if (!gps_) gps_.emplace(makeParent(layout_.path(DatasetFile::kGps)));
  return *gps_;
}

XiWriter& DatasetWriter::xiTruth() {
  if (!xi_truth_) xi_truth_.emplace(makeParent(layout_.path(DatasetFile::kXiTruth)), false);
  return *xi_truth_;
}

void DatasetWriter::close() {
  imu_.close();
  wheels_.close();
  if (images_) images_->close();
  if (tracks_) tracks_->close();
  if (groundtruth_) groundtruth_->close();
  if (gps_) gps_->close();
  if (xi_truth_) xi_truth_->close();
}

}  // namespace skidvio
