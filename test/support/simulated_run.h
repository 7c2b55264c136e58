#pragma once
/// A dataset folder run end to end as `skidvio run` runs it (the dataset's
/// config.yaml with overrides, the keyframes kept, the accuracy against its
/// ground truth), for the simulator-based tests.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tools/run/dataset_runner.h"
#include "tools/run/run_evaluation.h"

namespace skidvio::test {

/// What the tests look at of one keyframe.
struct KeyframeRecord {
  TimeNs t_ns = 0;
  Pose T_G_O;
  double camera_time_offset_s = 0.0;
};

struct SimulatedRun {
  RunSummary summary;
  std::vector<KeyframeRecord> records;
  std::optional<RunAccuracy> accuracy;
  double path_m = 0.0;  ///< planar path of the keyframe estimates
};

inline SimulatedRun runDatasetFolder(const std::filesystem::path& dataset, const std::vector<std::string>& overrides = {}) {
  const RunConfig config = loadRunConfig((dataset / "config.yaml").string(), overrides);
  SimulatedRun out;
  RunEstimate estimate;  // in memory, as the run's files would hold it
  RunCallbacks callbacks;
  callbacks.on_keyframe = [&](const KeyframeEstimate& e) {
    if (!out.records.empty()) out.path_m += (e.T_G_O.p - out.records.back().T_G_O.p).head<2>().norm();
    out.records.push_back({e.t_ns, e.T_G_O, e.camera_time_offset_s});
    estimate.poses.push_back({e.t_ns, e.T_G_O});
    estimate.xi.push_back({e.t_ns, e.xi, e.xi_sigma});
    estimate.pose_covariance.push_back({e.t_ns, e.P_O});
  };
  out.summary = runDataset(dataset.string(), config, CameraSource::kAuto, callbacks);
  out.accuracy = evaluateRun(std::move(estimate), dataset.string());
  return out;
}

/// How many of the events contain `text`.
inline long eventsContaining(const std::vector<HealthEvent>& events, const std::string& text) {
  long n = 0;
  for (const HealthEvent& e : events) n += e.what.find(text) != std::string::npos;
  return n;
}

/// How many of the run's events contain `text`.
inline long eventsContaining(const RunSummary& s, const std::string& text) { return eventsContaining(s.events, text); }

}  // namespace skidvio::test
