#include "tools/run/run_config.h"


namespace skidvio {

std::vector<ConfigSection> runConfigSections(RunConfig& config) {
  std::vector<ConfigSection> sections = configSections(config.base);
  sections.push_back(sectionOf("filter", config.filter, readEstimatorOptions, writeEstimatorOptions));
  sections.push_back(sectionOf("frontend", config.frontend, readFrontendOptions, writeFrontendOptions));
  return sections;
}

RunConfig loadRunConfig(const std::string& path, const std::vector<std::string>& overrides) {
  RunConfig config;
  loadConfigSections(loadYamlFile(path), path, overrides, runConfigSections(config));
  applyRobotConfig(config.base.robot, config.filter);
  return config;
}

std::string runConfigToYaml(RunConfig& config) {
  return configSectionsToYaml(runConfigSections(config),
                              "skidvio effective configuration (key reference: docs/config.md)");
}

}  // namespace skidvio
