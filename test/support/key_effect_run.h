#pragma once
/// The estimator over the first seconds of a simulated `short` run with
/// config overrides (`--set` syntax), for the config-key tests: each key is
/// read by the real config reader (loadRunConfig), mapped by applyRobotConfig
/// and fed to the Estimator, so a test shows a key's effect from the YAML to
/// the estimates and counters.
#include <memory>
#include <string>
#include <vector>

#include "filter/estimator_config.h"
#include "support/simulated_run.h"
#include "support/time_ordered_feed.h"
#include "tools/run/run_config.h"
#include "tools/sim/simulator.h"

namespace skidvio::test {

/// The simulated robot's config (config/sim_robot.yaml) with `overrides`.
inline RunConfig simRobotConfig(const std::vector<std::string>& overrides = {}) {
  return loadRunConfig(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml", overrides);
}

/// `short` seed 1 cut at 20 s: at rest until 3 s, then a straight and arcs,
/// over three terrains, with slips.
inline const sim::SimulatedData& shortStart() {
  static const sim::SimulatedData data = [] {
    sim::SimulatorOptions o = sim::builtinScenario("short");
    o.max_duration_s = 20.0;
    return sim::simulate(simRobotConfig().base.robot, o, 1);
  }();
  return data;
}

struct KeyEffectRun {
  RunConfig config;
  EstimatorCounters counters;
  std::vector<KeyframeEstimate> estimates;
  std::vector<HealthEvent> events;
};

/// The estimator with the simulated robot's config and `overrides` over `data`.
inline KeyEffectRun runWithKeys(const std::vector<std::string>& overrides, const sim::SimulatedData& data = shortStart()) {
  KeyEffectRun out;
  out.config = simRobotConfig(overrides);
  Estimator estimator(out.config.filter, calibrationFromRobot(out.config.base.robot));
  feedInTimeOrder(
      data, [&](const ImuSample& s, std::size_t) { estimator.addImu(s); },
      [&](const WheelSample& s, std::size_t) { estimator.addWheel(s); },
      [&](const FeatureFrame& f, std::size_t) { estimator.addFrame(f); });
  estimator.finish();
  out.estimates = estimator.takeEstimates();
  out.counters = estimator.counters();
  out.events = estimator.events();
  return out;
}

/// The estimator fed the samples of shortStart() from `begin_s` on until it
/// has initialized: its first state shows the start's keys.
inline std::unique_ptr<Estimator> startedEstimator(const std::vector<std::string>& overrides, double begin_s = 0.0) {
  const RunConfig config = simRobotConfig(overrides);
  auto estimator = std::make_unique<Estimator>(config.filter, calibrationFromRobot(config.base.robot));
  const TimeNs begin_ns = fromSeconds(begin_s);
  feedInTimeOrder(
      shortStart(),
      [&](const ImuSample& s, std::size_t) {
        if (s.t_ns >= begin_ns && !estimator->initialized()) estimator->addImu(s);
      },
      [&](const WheelSample& s, std::size_t) {
        if (s.t_ns >= begin_ns && !estimator->initialized()) estimator->addWheel(s);
      },
      [](const FeatureFrame&, std::size_t) {});
  return estimator;
}

}  // namespace skidvio::test
