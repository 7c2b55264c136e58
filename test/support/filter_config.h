#pragma once
/// The simulated robot's config (config/sim_robot.yaml) read with `--set`
/// overrides by the real readers of the robot, dataset and `filter:`
/// sections and mapped onto the estimator's options (applyRobotConfig), as
/// `skidvio run` does: the config-key tests start from the YAML key.
#include <string>
#include <vector>

#include "core/config_file.h"
#include "filter/estimator_config.h"

namespace skidvio::test {

struct FilterConfig {
  SkidvioConfig base;
  EstimatorOptions filter;
};

inline FilterConfig filterConfigWith(const std::vector<std::string>& overrides = {}) {
  const std::string path = std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml";
  FilterConfig c;
  std::vector<ConfigSection> sections = configSections(c.base);
  sections.push_back(sectionOf("filter", c.filter, readEstimatorOptions, writeEstimatorOptions));
  loadConfigSections(loadYamlFile(path), path, overrides, sections);
  applyRobotConfig(c.base.robot, c.filter);
  return c;
}

}  // namespace skidvio::test
