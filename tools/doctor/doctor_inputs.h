#pragma once
/// What the doctor reads from a dataset folder (docs/doctor.md): the IMU and
/// wheel streams whole, the stamps of the optional streams, and the camera's
/// numbers measured on a subsample of its images (or from its tracks). This
/// is the doctor's only file access; the analyses work on these in memory.
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/read_stats.h"
#include "frontend/frontend_options.h"
#include "tools/doctor/camera_statistics.h"

namespace skidvio {

struct DoctorInputs {
  std::vector<ImuSample> imu;
  std::vector<WheelSample> wheels;
  ReadStats imu_stats, wheel_stats;

  bool has_images = false;  ///< cam0/data.csv
  std::vector<TimeNs> image_stamps;
  ImageStreamStatistics image_statistics;  ///< over the subsample
  std::size_t image_step = 1;              ///< every image_step-th image was measured

  bool has_tracks = false;  ///< cam0/tracks.csv
  std::vector<TimeNs> track_stamps;
  TrackStreamStatistics track_statistics;

  bool has_gps = false;
  std::vector<TimeNs> gps_stamps;
};

/// Reads imu0 and wheel0 whole, the optional streams' stamps, and measures
/// every N-th image listed in cam0/data.csv so that at most max_images are
/// decoded (loadGreyImage, the frontend's mask when `frontend.mask_path` is
/// set). Throws InputError naming the file and line of bad input.
DoctorInputs readDoctorInputs(const Dataset& dataset, const FrontendOptions& frontend, std::size_t max_images = 100);

}  // namespace skidvio
