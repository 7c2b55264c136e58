#pragma once
/// `--profile NAME` of run, compare, montecarlo, check-config and the ROS
/// node (`~profile`): a named set of config overrides applied before the
/// user's own `--set` (which win), so a profile is nothing a config file
/// could not say. docs/config.md "Profiles" lists every key each changes
/// and the measurements it was chosen by.
#include <string>
#include <vector>

namespace skidvio {

struct RunProfile {
  std::string name;
  std::string summary;                 ///< one line for --help
  std::vector<std::string> overrides;  ///< "key=value", as --set
};

/// The built-in profiles, `default` (no override) first.
const std::vector<RunProfile>& runProfiles();

/// The overrides of profile `name` followed by `overrides`. Throws InputError
/// naming `option` (e.g. "--profile") and the valid names for an unknown one.
std::vector<std::string> withProfile(const std::string& name, const std::vector<std::string>& overrides,
                                     const std::string& option = "--profile");

/// "default, low-cpu": for option help texts.
std::string runProfileNames();

}  // namespace skidvio
