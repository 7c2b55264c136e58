#include "tools/sim/image_export.h"

#include <opencv2/imgcodecs.hpp>

#include <atomic>
#include <chrono>
#include <exception>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "core/camera_model.h"
#include "core/dataset.h"
#include "core/sensor_files.h"

namespace skidvio::sim {

ImageExportStats writeRenderedImages(const ImageRenderer& renderer, const std::vector<TimeNs>& t_ns,
                                     const std::vector<Pose>& T_G_C, const std::filesystem::path& dataset_dir,
                                     const ImageExportOptions& options, const ImageExportProgress& progress) {
  if (options.every < 1 || options.threads < 1 || options.png_compression < 0 || options.png_compression > 9)
    throw std::invalid_argument("image export: every and threads must be >= 1, png_compression 0..9");
  if (t_ns.size() != T_G_C.size()) throw std::invalid_argument("image export: one pose per timestamp");
  const DatasetLayout layout(dataset_dir);
  std::filesystem::create_directories(layout.imageDir());

  std::vector<std::size_t> frames;
  for (std::size_t i = 0; i < t_ns.size(); i += static_cast<std::size_t>(options.every)) frames.push_back(i);
  std::vector<std::uintmax_t> sizes(frames.size(), 0);
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::exception_ptr error;
  std::atomic<std::int64_t> render_ns{0}, encode_ns{0};
  const std::vector<int> png_params = {cv::IMWRITE_PNG_COMPRESSION, options.png_compression};

  auto work = [&](bool report) {
    try {
      while (!failed) {
        const std::size_t j = next++;
        if (j >= frames.size()) break;
        const std::size_t i = frames[j];
        const auto t0 = std::chrono::steady_clock::now();
        const cv::Mat image = renderer.render(T_G_C[i], i);
        const auto t1 = std::chrono::steady_clock::now();
        std::vector<unsigned char> png;
        const std::filesystem::path path = layout.imageDir() / (std::to_string(t_ns[i]) + ".png");
        if (!cv::imencode(".png", image, png, png_params))
          throw std::runtime_error(path.string() + ": cannot encode the image");
        std::ofstream f(path, std::ios::binary);
        f.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
        f.close();
        if (!f) throw std::runtime_error(path.string() + ": cannot write the image");
        sizes[j] = png.size();
        const auto t2 = std::chrono::steady_clock::now();
        render_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
        encode_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(t2 - t1).count();
        const std::size_t d = ++done;
        if (report && progress) progress(d, frames.size());
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> workers;
  for (int k = 1; k < options.threads; ++k) workers.emplace_back(work, false);
  work(true);
  for (std::thread& t : workers) t.join();
  if (error) std::rethrow_exception(error);

  ImageListWriter list(layout.root / datasetFileName(DatasetFile::kImages));
  ImageExportStats stats;
  for (std::size_t j = 0; j < frames.size(); ++j) {
    list.write(ImageEntry{t_ns[frames[j]], std::to_string(t_ns[frames[j]]) + ".png"});
    stats.bytes += sizes[j];
  }
  list.close();
  stats.images = frames.size();
  stats.render_cpu_s = 1e-9 * static_cast<double>(render_ns.load());
  stats.encode_cpu_s = 1e-9 * static_cast<double>(encode_ns.load());
  if (progress) progress(frames.size(), frames.size());
  return stats;
}

ImageExportStats writeSimulationImages(const SimulatedData& data, const RobotConfig& robot,
                                       const std::filesystem::path& dataset_dir, const ImageExportOptions& options,
                                       const ImageExportProgress& progress) {
  const std::unique_ptr<CameraModel> camera = makeCamera(robot.camera.intrinsics);
  std::vector<Vec3> path_G;
  std::vector<TimeNs> stamps;
  for (const Pose& T_G_C : data.camera_poses) path_G.push_back(T_G_C.p);
  for (const FeatureFrame& f : data.frames) stamps.push_back(f.t_ns);
  const ImageRenderer renderer(RenderOptions{}, *camera, *data.terrain, *data.world, data.render_seed, path_G);
  return writeRenderedImages(renderer, stamps, data.camera_poses, dataset_dir, options, progress);
}

}  // namespace skidvio::sim
