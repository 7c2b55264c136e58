// Fuzz target: the run config (robot, dataset, filter, frontend, ba
// sections) through loadRunConfig (tools/run/run_config.h). A config that
// loads is written back and must load again (runConfigToYaml's promise).
#include "core/error.h"
#include "fuzz/fuzz_input.h"
#include "tools/run/run_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = skidvio::fuzz::writeInputFile(data, size, "config.yaml");
  skidvio::RunConfig config;
  try {
    config = skidvio::loadRunConfig(path.string());
  } catch (const skidvio::InputError&) {
    return 0;
  }
  const std::string written = skidvio::runConfigToYaml(config);
  const auto again = skidvio::fuzz::writeInputFile(reinterpret_cast<const std::uint8_t*>(written.data()),
                                                   written.size(), "config_used.yaml");
  try {
    skidvio::loadRunConfig(again.string());
  } catch (const skidvio::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    skidvio::fuzz::violated("a loaded config written back loads again");
  }
  return 0;
}
