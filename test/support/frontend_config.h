#pragma once
/// Frontend options read from `frontend:` section text (e.g.
/// "num_features: 60\n") by the real reader, for the config-key tests.
#include <string>

#include "frontend/frontend_options.h"

namespace skidvio::test {

inline FrontendOptions frontendOptionsFrom(const std::string& section_yaml) {
  ConfigReader in(YAML::Load(section_yaml), "frontend.yaml");
  FrontendOptions options;
  readFrontendOptions(in, options);
  in.finish();
  return options;
}

}  // namespace skidvio::test
