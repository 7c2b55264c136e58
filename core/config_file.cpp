#include "core/config_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace skidvio {

namespace {

constexpr const char* kEffectiveConfigHeader =
    "skidvio effective configuration (key reference: docs/config.md).\n"
    "Loading this file gives the same values back.";

}  // namespace

std::vector<ConfigSection> configSections(SkidvioConfig& config) {
  ConfigSection robot;
  robot.name = "robot";
  robot.read = [&config](ConfigReader& root) { readRobotConfig(root, config.robot); };
  robot.write = [&config](ConfigWriter& root) { writeRobotConfig(root, config.robot); };
  return {robot, sectionOf("dataset", config.dataset, readDatasetOptions, writeDatasetOptions)};
}

YAML::Node parseYaml(const std::string& yaml_text, const std::string& source_name) {
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    const std::size_t line = e.mark.is_null() || e.mark.line < 0 ? 0 : static_cast<std::size_t>(e.mark.line) + 1;
    throw InputError(source_name, line, "YAML syntax error: " + e.msg);
  }
}

void loadConfigSections(YAML::Node document, const std::string& source_name,
                        const std::vector<std::string>& overrides, const std::vector<ConfigSection>& sections) {
  std::vector<ConfigOverride> applied;
  for (const std::string& o : overrides) applied.push_back(applyOverride(document, o, source_name));
  ConfigReader root(document, source_name, applied);
  for (const ConfigSection& section : sections) section.read(root);
  root.finish();
}

std::string configSectionsToYaml(const std::vector<ConfigSection>& sections, const std::string& header) {
  ConfigWriter out;
  if (!header.empty()) out.comment(header);
  for (const ConfigSection& section : sections) section.write(out);
  return out.str();
}

SkidvioConfig parseConfig(const std::string& yaml_text, const std::string& source_name,
                          const std::vector<std::string>& overrides) {
  SkidvioConfig config;
  loadConfigSections(parseYaml(yaml_text, source_name), source_name, overrides, configSections(config));
  return config;
}

YAML::Node loadYamlFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "is a folder, expected the " + what + " file");
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the " + what + " file");
  std::ostringstream text;
  text << in.rdbuf();
  return parseYaml(text.str(), path);
}

SkidvioConfig loadConfigFile(const std::string& path, const std::vector<std::string>& overrides) {
  SkidvioConfig config;
  loadConfigSections(loadYamlFile(path), path, overrides, configSections(config));
  return config;
}

std::string configToYaml(const SkidvioConfig& config) {
  SkidvioConfig copy = config;  // sections bind non-const references
  return configSectionsToYaml(configSections(copy), kEffectiveConfigHeader);
}

void writeConfigFile(const SkidvioConfig& config, const std::string& path) {
  const std::string text = configToYaml(config);
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot write the config file");
  out << text;
  out.flush();
  if (!out) throw InputError(path, "error while writing the config file");
}

}  // namespace skidvio
