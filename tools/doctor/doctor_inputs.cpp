#include "tools/doctor/doctor_inputs.h"

#include <algorithm>
#include <optional>

#include "frontend/image_loader.h"

namespace skidvio {

DoctorInputs readDoctorInputs(const Dataset& dataset, const FrontendOptions& frontend, std::size_t max_images) {
  DoctorInputs in;
  {
    ImuReader reader = dataset.openImu();
    in.imu = reader.readAll();
    in.imu_stats = reader.stats();
  }
  {
    WheelReader reader = dataset.openWheels();
    in.wheels = reader.readAll();
    in.wheel_stats = reader.stats();
  }
  if (dataset.has(DatasetFile::kImages)) {
    in.has_images = true;
    const std::vector<ImageEntry> images = dataset.openImages().readAll();
    for (const ImageEntry& image : images) in.image_stamps.push_back(image.t_ns);
    in.image_step = std::max<std::size_t>(1, (images.size() + max_images - 1) / std::max<std::size_t>(1, max_images));
    // The accumulator needs the mask, and the mask the image size: made at the first image.
    std::optional<ImageStatisticsAccumulator> statistics;
    for (std::size_t k = 0; k < images.size(); k += in.image_step) {
      const cv::Mat grey = loadGreyImage(dataset.layout().imagePath(images[k]).string());
      if (!statistics) {
        const cv::Mat usable =
            frontend.mask_path.empty() ? cv::Mat() : loadMask(frontend.mask_path, grey.cols, grey.rows);
        statistics.emplace(frontend, usable);
      }
      statistics->add(grey);
    }
    if (statistics) in.image_statistics = statistics->result();
  }
  if (dataset.has(DatasetFile::kTracks)) {
    in.has_tracks = true;
    TracksReader reader = dataset.openTracks();
    TrackStatisticsAccumulator statistics;
    FeatureFrame frame;
    while (reader.next(frame)) {
      in.track_stamps.push_back(frame.t_ns);
      statistics.add(frame);
    }
    in.track_statistics = statistics.result();
  }
  if (dataset.has(DatasetFile::kGps)) {
    in.has_gps = true;
    for (const GpsSample& s : dataset.openGps().readAll()) in.gps_stamps.push_back(s.t_ns);
  }
  return in;
}

}  // namespace skidvio
