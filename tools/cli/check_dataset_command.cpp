// skidvio check-dataset DIR [--strict] [--images]: open a dataset folder,
// stream every file through its strict reader and report, per file, rows,
// time span, mean rate, dropped samples and the first warnings
// (docs/dataset_format.md); with --images also decode every listed image.
// Exit 0 when the dataset is usable, 2 otherwise (the errors are printed).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "core/config_file.h"
#include "core/dataset.h"
#include "core/error.h"
#include "core/sensor_files.h"
#include "filter/estimator_options.h"
#include "frontend/image_loader.h"
#include "tools/cli/commands.h"

namespace skidvio::cli {
namespace {

struct FileReport {
  ReadStats stats;
  std::size_t missing_images = 0;
  std::string first_missing_image;
  /// With --images: listed images that exist but do not decode, or whose
  /// size is not the camera's (config.yaml) or the first image's.
  std::size_t unreadable_images = 0;
  std::string first_unreadable_image;
  /// IMU and wheel rows beyond SampleRangeOptions (the estimator drops them).
  std::size_t out_of_range = 0;
  /// IMU: mean |a_m| over the file, m/s^2 (a robot's mean acceleration over
  /// a recording is ~0, so this is ~gravity for an accelerometer in m/s^2).
  double mean_accel_norm = 0.0;
};

/// Mean |a_m| outside [1 - kGravityTolerance, 1 + kGravityTolerance] x g is
/// no gravity: a dead accelerometer, g units, or not an accelerometer.
constexpr double kGravityTolerance = 0.3;
constexpr double kGravity = 9.81;

/// Reads every sample of reader; its stats.
template <typename Reader, typename Sample>
ReadStats drain(Reader reader, Sample sample) {
  while (reader.next(sample)) {
  }
  return reader.stats();
}

std::string formatSeconds(TimeNs t_ns) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f s", toSeconds(t_ns));
  return buf;
}

void printStats(DatasetFile file, const FileReport& report) {
  const ReadStats& s = report.stats;
  const bool tracks = file == DatasetFile::kTracks;
  char rate[32];
  std::snprintf(rate, sizeof(rate), "%.2f Hz", s.meanRateHz());
  std::cout << "  " << datasetFileName(file) << ": " << s.samples << (tracks ? " frames" : " rows");
  if (tracks) std::cout << " (" << s.data_rows - s.dropped() << " observations)";
  std::cout << ", " << s.first_t_ns << " .. " << s.last_t_ns << " ns (" << formatSeconds(s.spanNs()) << "), " << rate
            << ", dropped " << s.dropped() << " (duplicated " << s.duplicated << ", out of order " << s.out_of_order
            << ", jumped ahead " << s.jumps;
  if (tracks) std::cout << ", duplicate feature ids " << s.duplicate_ids;
  std::cout << ")\n";
  for (const std::string& w : s.warnings) std::cout << "    warning: " << w << "\n";
  if (s.warning_count > s.warnings.size()) {
    std::cout << "    (" << s.warning_count - s.warnings.size() << " more warnings)\n";
  }
  if (report.missing_images > 0) {
    std::cout << "    warning: " << report.missing_images << " listed images are missing from cam0/data/, e.g. "
              << report.first_missing_image << "\n";
  }
  if (report.unreadable_images > 0) {
    std::cout << "    warning: " << report.unreadable_images
              << " listed images do not load (each costs its frame in a run); the first: "
              << report.first_unreadable_image << "\n";
  }
}

// The camera size the dataset's config.yaml gives, {0, 0} without one.
std::pair<int, int> configuredImageSize(const std::string& dir) {
  const std::filesystem::path config = std::filesystem::path(dir) / "config.yaml";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(config, ec)) return {0, 0};
  try {
    const CameraIntrinsics& c = loadConfigFile(config.string()).robot.camera.intrinsics;
    return {c.width, c.height};
  } catch (const InputError&) {
    return {0, 0};  // check-config reports a bad config; the images are checked among themselves
  }
}

// Decodes one listed image as a run would; its problem, or empty.
std::string imageProblem(const std::string& path, std::pair<int, int>& expected_size) {
  try {
    const cv::Mat grey = loadGreyImage(path);
    if (expected_size.first == 0) expected_size = {grey.cols, grey.rows};
    if (grey.cols != expected_size.first || grey.rows != expected_size.second)
      return path + ": " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) + " px, expected " +
             std::to_string(expected_size.first) + "x" + std::to_string(expected_size.second);
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

FileReport checkFile(const Dataset& dataset, DatasetFile file, bool decode_images,
                     std::pair<int, int> image_size) {
  FileReport report;
  switch (file) {
    case DatasetFile::kImu: {
      const SampleRangeOptions range;
      ImuReader reader = dataset.openImu();
      ImuSample s;
      double sum_norm = 0.0;
      while (reader.next(s)) {
        sum_norm += s.a_m.norm();
        if (s.w_m.cwiseAbs().maxCoeff() > range.max_gyro_rad_s || s.a_m.cwiseAbs().maxCoeff() > range.max_accel_m_s2)
          ++report.out_of_range;
      }
      report.stats = reader.stats();
      if (report.stats.samples > 0) report.mean_accel_norm = sum_norm / static_cast<double>(report.stats.samples);
      break;
    }
    case DatasetFile::kWheels: {
      const SampleRangeOptions range;
      WheelReader reader = dataset.openWheels();
      WheelSample s;
      while (reader.next(s))
        if (std::max(std::abs(s.v_left), std::abs(s.v_right)) > range.max_wheel_speed_m_s) ++report.out_of_range;
      report.stats = reader.stats();
      break;
    }
    case DatasetFile::kTracks:
      report.stats = drain(dataset.openTracks(), FeatureFrame{});
      break;
    case DatasetFile::kGroundtruth:
      report.stats = drain(dataset.openGroundtruth(), StampedPose{});
      break;
    case DatasetFile::kGps:
      report.stats = drain(dataset.openGps(), GpsSample{});
      break;
    case DatasetFile::kXiTruth:
      report.stats = drain(dataset.openXiTruth(), StampedXi{});
      break;
    case DatasetFile::kImages: {
      ImageListReader reader = dataset.openImages();
      ImageEntry image;
      while (reader.next(image)) {
        std::error_code ec;
        const std::string path = dataset.layout().imagePath(image).string();
        if (!std::filesystem::is_regular_file(path, ec)) {
          if (report.missing_images++ == 0) report.first_missing_image = path;
        } else if (decode_images) {
          const std::string problem = imageProblem(path, image_size);
          if (!problem.empty() && report.unreadable_images++ == 0) report.first_unreadable_image = problem;
        }
      }
      report.stats = reader.stats();
      break;
    }
  }
  return report;
}

int checkDataset(const std::string& dir, bool strict, bool decode_images) {
  const Dataset dataset(dir, strict ? TimestampPolicy::kError : TimestampPolicy::kDropAndWarn);
  std::cout << "dataset " << dir << (strict ? " (strict: duplicated or out-of-order timestamps are errors)" : "")
            << "\n";
  std::size_t errors = 0;
  ReadStats imu, wheels;
  const std::pair<int, int> image_size = decode_images ? configuredImageSize(dir) : std::pair<int, int>{0, 0};
  for (DatasetFile file : kAllDatasetFiles) {
    if (!dataset.has(file)) {
      std::cout << "  " << datasetFileName(file) << ": absent (optional)\n";
      continue;
    }
    try {
      const FileReport report = checkFile(dataset, file, decode_images, image_size);
      printStats(file, report);
      if (file == DatasetFile::kImu) imu = report.stats;
      if (file == DatasetFile::kWheels) wheels = report.stats;
      if (strict && report.missing_images + report.unreadable_images > 0) ++errors;
      if (report.out_of_range > 0) {
        std::cout << "    warning: " << report.out_of_range
                  << " rows beyond the physical range (|w| > 10 rad/s, |a| > 100 m/s^2, |speed| > 10 m/s per axis"
                     " or track): the estimator drops them\n";
      }
      if (file == DatasetFile::kImu && report.stats.samples > 0 &&
          std::abs(report.mean_accel_norm / kGravity - 1.0) > kGravityTolerance) {
        std::cout << "  error: " << datasetFileName(file) << ": the mean accelerometer magnitude is "
                  << report.mean_accel_norm << " m/s^2, not gravity (~" << kGravity
                  << "): a dead accelerometer, readings in g instead of m/s^2, or not accelerometer columns\n";
        ++errors;
      }
    } catch (const std::exception& e) {
      std::cout << "  " << datasetFileName(file) << ": error: " << e.what() << "\n";
      ++errors;
    }
  }
  if (imu.samples > 0 && wheels.samples > 0) {
    const TimeNs begin = std::max(imu.first_t_ns, wheels.first_t_ns);
    const TimeNs end = std::min(imu.last_t_ns, wheels.last_t_ns);
    if (end <= begin) {
      std::cout << "  error: imu0 and wheel0 do not overlap in time\n";
      ++errors;
    } else {
      std::cout << "  imu0 and wheel0 overlap for " << formatSeconds(end - begin) << "\n";
    }
  }
  if (errors > 0) {
    std::cerr << "skidvio: error: dataset " << dir << " is not usable (" << errors << " problem"
              << (errors > 1 ? "s" : "") << ", see above)\n";
    return 2;
  }
  std::cout << "usable\n";
  return 0;
}

}  // namespace

void addCheckDatasetCommand(CLI::App& app, Commands& commands) {
  CLI::App* sub = app.add_subcommand(
      "check-dataset", "Read every file of a dataset folder strictly and report rows, rates and problems");
  auto dir = std::make_shared<std::string>();
  auto strict = std::make_shared<bool>(false);
  sub->add_option("DIR", *dir, "dataset folder (imu0/, wheel0/, optional cam0/, groundtruth/, gps0/, truth/)")
      ->required();
  sub->add_flag("--strict", *strict,
                "treat duplicated or out-of-order timestamps, duplicate feature ids and missing (with --images: unreadable) images as errors "
                "(default: drop and warn)");
  auto images = std::make_shared<bool>(false);
  sub->add_flag("--images", *images,
                "also decode every listed image and check its size against config.yaml's camera (slow: a run's "
                "decoding of every frame)");
  commands.push_back({sub, [dir, strict, images]() { return checkDataset(*dir, *strict, *images); }});
}

}  // namespace skidvio::cli
