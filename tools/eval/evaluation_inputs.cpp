#include "tools/eval/evaluation_inputs.h"

#include "core/dataset.h"
#include "core/error.h"
#include "core/tum_file.h"

namespace skidvio {
namespace {

template <typename Reader>
auto readAllNoting(Reader reader, std::vector<std::string>* notes) {
  auto samples = reader.readAll();
  if (notes && reader.stats().dropped() > 0) {
    notes->push_back(reader.file() + ": dropped " + std::to_string(reader.stats().dropped()) +
                     " rows with duplicated or out-of-order timestamps");
  }
  return samples;
}

bool isCsv(const std::filesystem::path& path) { return path.extension() == ".csv"; }

std::vector<StampedPose> readTrajectory(const std::filesystem::path& path, std::vector<std::string>* notes) {
  if (isCsv(path)) return readAllNoting(GroundtruthReader(path), notes);
  return readAllNoting(TumReader(path), notes);
}

}  // namespace

std::vector<StampedPose> readTrajectoryFile(const std::filesystem::path& path) { return readTrajectory(path, nullptr); }

EvaluationInputs loadEvaluationInputs(const EvaluationFiles& files, std::vector<std::string>* notes) {
  EvaluationInputs in;
  std::optional<std::filesystem::path> gt = files.groundtruth, gps = files.gps, xi_truth = files.xi_truth;
  if (files.dataset) {
    std::error_code ec;
    if (!std::filesystem::is_directory(*files.dataset, ec)) {
      throw InputError(files.dataset->string(), "the dataset folder does not exist");
    }
    const DatasetLayout layout(*files.dataset);
    auto fromDataset = [&](std::optional<std::filesystem::path>& slot, DatasetFile file) {
      if (!slot && std::filesystem::is_regular_file(layout.path(file), ec)) slot = layout.path(file);
    };
    fromDataset(gt, DatasetFile::kGroundtruth);
    fromDataset(gps, DatasetFile::kGps);
    fromDataset(xi_truth, DatasetFile::kXiTruth);
  }
  in.estimate_name = files.estimate.string();
  in.estimate = readTrajectory(files.estimate, notes);
  if (gt) {
    in.groundtruth_name = gt->string();
    in.groundtruth = readTrajectory(*gt, notes);
  }
  if (gps) {
    in.gps_name = gps->string();
    in.gps = readAllNoting(GpsReader(*gps), notes);
  }
  if (files.xi_estimate) {
    in.xi_estimate_name = files.xi_estimate->string();
    in.xi_estimate = readAllNoting(XiReader(*files.xi_estimate), notes);
  }
  if (xi_truth) {
    in.xi_truth_name = xi_truth->string();
    in.xi_truth = readAllNoting(XiReader(*xi_truth), notes);
  }
  if (files.pose_covariance) {
    in.pose_covariance_name = files.pose_covariance->string();
    in.pose_covariance = readAllNoting(PoseCovReader(*files.pose_covariance), notes);
  }
  return in;
}

}  // namespace skidvio
