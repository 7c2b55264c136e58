#include "tools/run/run_config.h"

#include <filesystem>

namespace skidvio {

std::vector<ConfigSection> runConfigSections(RunConfig& config) {
  std::vector<ConfigSection> sections = configSections(config.base);
  sections.push_back(sectionOf("filter", config.filter, readEstimatorOptions, writeEstimatorOptions));
  sections.push_back(sectionOf("frontend", config.frontend, readFrontendOptions, writeFrontendOptions));
  ConfigSection estimator;
  estimator.name = "estimator";
  estimator.read = [&config](ConfigReader& root) { root.readEnum("estimator", config.estimator, estimatorKindNames()); };
  estimator.write = [&config](ConfigWriter& root) {
    root.writeEnum("estimator", config.estimator, estimatorKindNames(), "filter | ba (docs/ba.md)");
  };
  sections.push_back(estimator);
  sections.push_back(sectionOf("ba", config.ba, readBaOptions, writeBaOptions));
  return sections;
}

RunConfig loadRunConfig(const std::string& path, const std::vector<std::string>& overrides) {
  RunConfig config;
  loadConfigSections(loadYamlFile(path), path, overrides, runConfigSections(config));
  applyRobotConfig(config.base.robot, config.filter);
  // A relative mask path is the config file's neighbour, wherever the run
  // starts; config_used.yaml then records where it was found.
  const std::filesystem::path mask = config.frontend.mask_path;
  if (!mask.empty() && mask.is_relative())
    config.frontend.mask_path = (std::filesystem::path(path).parent_path() / mask).lexically_normal().string();
  return config;
}

std::string runConfigToYaml(RunConfig& config) {
  return configSectionsToYaml(runConfigSections(config),
                              "skidvio effective configuration (key reference: docs/config.md)");
}

}  // namespace skidvio
