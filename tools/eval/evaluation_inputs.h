#pragma once
/// Reading the files `skidvio eval` (and `skidvio run`'s automatic
/// evaluation) compares (docs/evaluation.md "Inputs").
#include <filesystem>
#include <optional>
#include <vector>

#include "core/sensor_data.h"
#include "tools/eval/evaluation_report.h"

namespace skidvio {

/// Which files to read. A dataset folder supplies groundtruth/data.csv,
/// gps0/data.csv and truth/xi.csv when they exist; an explicit file replaces
/// the dataset's. Only the estimate is required.
struct EvaluationFiles {
  std::filesystem::path estimate;  ///< trajectory, TUM (or ASL groundtruth-style CSV if it ends in .csv)
  std::optional<std::filesystem::path> dataset;
  std::optional<std::filesystem::path> groundtruth;  ///< .csv: ASL groundtruth format, otherwise TUM
  std::optional<std::filesystem::path> gps;          ///< gps0/data.csv format
  std::optional<std::filesystem::path> xi_estimate;  ///< xi.csv (with or without sigma)
  std::optional<std::filesystem::path> xi_truth;     ///< truth/xi.csv format
  std::optional<std::filesystem::path> pose_covariance;  ///< pose_cov.csv (core/pose_cov_file.h)
};

/// A trajectory file: a path ending in ".csv" is read as ASL groundtruth
/// (#timestamp [ns],p_x,...,q_w,q_x,q_y,q_z), anything else as TUM.
/// InputError "file:line: ..." on any bad row, a missing or empty file.
std::vector<StampedPose> readTrajectoryFile(const std::filesystem::path& path);

/// Reads every given file strictly (InputError naming file and line).
/// Rows with duplicated or out-of-order timestamps are dropped; how many is
/// returned in `notes`.
EvaluationInputs loadEvaluationInputs(const EvaluationFiles& files, std::vector<std::string>* notes = nullptr);

}  // namespace skidvio
