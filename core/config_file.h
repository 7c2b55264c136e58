#pragma once
/// The skidvio configuration file: load (with command-line overrides),
/// validate, and write back the effective configuration (docs/config.md).
///
/// A file is a YAML map of top-level keys. Each part of the program owns
/// some of them through a ConfigSection: a read function over the root
/// ConfigReader and a write function over the root ConfigWriter. Loading runs
/// every section's reader and then the unknown-key check, so a key that no
/// section reads is an error naming its path, file and line.
///
/// Adding a section for a module (for example `filter:`):
///  1. In the module, a struct with in-class defaults and a read/write pair:
///       struct FilterOptions { int max_clones = 11; ... };
///       void readFilterOptions(ConfigReader& in, FilterOptions& o);   // in = the `filter:` section
///       void writeFilterOptions(ConfigWriter& out, const FilterOptions& o);
///  2. Bind it in the configuration that holds it. For SkidvioConfig: add a
///     member and one entry to configSections() (config_file.cpp):
///       sectionOf("filter", config.filter, readFilterOptions, writeFilterOptions)
///     A module that core cannot depend on (filter/, tools/) keeps its own
///     top-level struct instead, e.g. { SkidvioConfig base; FilterOptions filter; },
///     whose section list is configSections(base) plus its own sectionOf(...);
///     loadConfigSections/configSectionsToYaml do the rest.
///  3. Document every key in docs/config.md and, if the shipped configs should
///     state it, add it to config/*.yaml.
#include <functional>
#include <string>
#include <vector>

#include "core/config_reader.h"
#include "core/dataset_options.h"
#include "core/robot_config.h"

namespace skidvio {

/// Everything the current program reads from a config file.
struct SkidvioConfig {
  RobotConfig robot;        ///< top-level imu, wheels, kinematics, camera, T_I_O
  DatasetOptions dataset;   ///< dataset:
};

/// One top-level part of a config: reads its keys from the root reader,
/// writes them to the root writer.
struct ConfigSection {
  std::string name;  ///< for messages and docs
  std::function<void(ConfigReader& root)> read;
  std::function<void(ConfigWriter& root)> write;
};

/// A section stored under the top-level key `key`, read and written by a
/// section-level function pair. `options` must outlive the section.
template <class Options>
ConfigSection sectionOf(const std::string& key, Options& options, void (*read)(ConfigReader&, Options&),
                        void (*write)(ConfigWriter&, const Options&)) {
  ConfigSection section;
  section.name = key;
  section.read = [key, &options, read](ConfigReader& root) {
    ConfigReader in = root.child(key);
    read(in, options);
  };
  section.write = [key, &options, write](ConfigWriter& root) {
    root.beginSection(key);
    write(root, options);
    root.endSection();
  };
  return section;
}

/// The sections of SkidvioConfig, bound to `config` (which must outlive them).
std::vector<ConfigSection> configSections(SkidvioConfig& config);

/// Parses YAML text; a syntax error is an InputError at its line.
YAML::Node parseYaml(const std::string& yaml_text, const std::string& source_name);

/// Reads and parses a YAML file; InputError naming the path when it cannot be
/// opened (`what` says which file it is: "config", "scenario", ...) or at the
/// line of a syntax error.
YAML::Node loadYamlFile(const std::string& path, const std::string& what = "config");

/// Applies the overrides ("key.path=value", applyOverride) to the document,
/// runs every section's reader and the unknown-key check. Throws InputError.
void loadConfigSections(YAML::Node document, const std::string& source_name,
                        const std::vector<std::string>& overrides, const std::vector<ConfigSection>& sections);

/// The YAML text of the sections' current values, preceded by `header`
/// comment lines (may be empty).
std::string configSectionsToYaml(const std::vector<ConfigSection>& sections, const std::string& header = "");

/// A config from YAML text; `source_name` is the file name used in errors.
SkidvioConfig parseConfig(const std::string& yaml_text, const std::string& source_name,
                          const std::vector<std::string>& overrides = {});

/// Loads and validates a config file, after applying `overrides`
/// ("key.path=value", the value a YAML scalar or flow list). Throws
/// InputError naming file, line and key path.
SkidvioConfig loadConfigFile(const std::string& path, const std::vector<std::string>& overrides = {});

/// The effective configuration as YAML; loadConfigFile of it gives `config` back.
std::string configToYaml(const SkidvioConfig& config);

/// Writes configToYaml(config) to `path`; InputError when it cannot.
void writeConfigFile(const SkidvioConfig& config, const std::string& path);

}  // namespace skidvio
