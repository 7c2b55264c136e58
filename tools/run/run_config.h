#pragma once
/// Everything `skidvio run` reads from a config file: the robot and dataset
/// sections of core (SkidvioConfig), the `filter:` section and the
/// `frontend:` section, the estimator choice and the BA's `ba:` section
/// (docs/config.md).
#include <string>
#include <vector>

#include "core/config_file.h"
#include "filter/estimator_config.h"
#include "frontend/frontend_options.h"
#include "tools/ba/ba_config.h"

namespace skidvio {

struct RunConfig {
  SkidvioConfig base;
  /// Which estimator runs (top-level key `estimator`): the filter, or the
  /// sliding-window BA (tools/ba, docs/ba.md), which reads `filter:` too.
  EstimatorKind estimator = EstimatorKind::kFilter;
  EstimatorOptions filter;   ///< its robot-derived fields are filled by loadRunConfig
  FrontendOptions frontend;
  ba::BaOptions ba;
};

/// The sections of a RunConfig, bound to `config`.
std::vector<ConfigSection> runConfigSections(RunConfig& config);

/// Loads, validates (unknown keys are errors), applies the overrides
/// ("filter.max_clones=15") and maps the robot config onto the filter
/// options (applyRobotConfig). Throws InputError.
RunConfig loadRunConfig(const std::string& path, const std::vector<std::string>& overrides = {});

/// The effective configuration as YAML (loads back to the same values).
std::string runConfigToYaml(RunConfig& config);

}  // namespace skidvio
