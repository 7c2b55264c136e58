#pragma once
/// Writes rendered camera images of a simulation into a dataset folder
/// (DESIGN.md section 10): cam0/data.csv (`#timestamp [ns],filename`) and
/// cam0/data/<t_ns>.png, beside the tracks.csv that dataset_export.h writes.
/// Frames are rendered by up to `threads` workers (the calling thread is one
/// of them); each image depends only on its frame, so the bytes do not depend
/// on the number of threads.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "core/pose.h"
#include "core/types.h"
#include "core/config_file.h"
#include "tools/sim/image_renderer.h"
#include "tools/sim/simulator.h"

namespace skidvio::sim {

struct ImageExportOptions {
  int every = 1;            ///< render every N-th camera frame (1 = all)
  int threads = 2;          ///< workers, >= 1
  int png_compression = 3;  ///< zlib level 0..9 (cv::IMWRITE_PNG_COMPRESSION)
};

struct ImageExportStats {
  std::size_t images = 0;
  std::uintmax_t bytes = 0;       ///< total PNG size
  double render_cpu_s = 0.0;      ///< summed over workers: rendering only
  double encode_cpu_s = 0.0;      ///< summed over workers: PNG encoding and writing
};

/// Progress: images written so far and the total; called on the calling thread.
using ImageExportProgress = std::function<void(std::size_t done, std::size_t total)>;

/// Renders frame i (i = 0, every, 2 every, ...) from T_G_C[i] with frame index
/// i (the noise seed), stamped t_ns[i]. t_ns and T_G_C have the same length,
/// t_ns strictly increasing. Throws std::invalid_argument on bad options and
/// std::runtime_error naming the file when an image cannot be written.
ImageExportStats writeRenderedImages(const ImageRenderer& renderer, const std::vector<TimeNs>& t_ns,
                                     const std::vector<Pose>& T_G_C, const std::filesystem::path& dataset_dir,
                                     const ImageExportOptions& options, const ImageExportProgress& progress = {});

/// The images of a whole simulation (`simulate --render`): its camera poses
/// and frame stamps, rendered with the robot's camera and the simulated world.
ImageExportStats writeSimulationImages(const SimulatedData& data, const RobotConfig& robot,
                                       const std::filesystem::path& dataset_dir, const ImageExportOptions& options,
                                       const ImageExportProgress& progress = {});

}  // namespace skidvio::sim
