// skidvio check-config FILE [--set key=value]... [--profile NAME]: load and validate a config,
// print the effective configuration as YAML (stdout). A bad config is an
// InputError, which main prints with file, line and key path (exit 2).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "tools/run/run_config.h"
#include "tools/run/run_profile.h"
#include "tools/cli/commands.h"

namespace skidvio::cli {

void addCheckConfigCommand(CLI::App& app, Commands& commands) {
  CLI::App* sub = app.add_subcommand(
      "check-config", "Validate a config file and print the effective configuration (YAML) it gives");
  auto file = std::make_shared<std::string>();
  auto overrides = std::make_shared<std::vector<std::string>>();
  sub->add_option("FILE", *file, "config file (YAML), e.g. config/sim_robot.yaml")->required();
  sub->add_option("--set", *overrides, "override a key, e.g. --set imu.rate_hz=400 (repeatable)")
      ->allow_extra_args(false);
  auto profile = std::make_shared<std::string>("default");
  sub->add_option("--profile", *profile,
                  "config profile under the --set overrides: " + runProfileNames() + " (docs/config.md \"Profiles\")");
  commands.push_back({sub, [file, overrides, profile]() {
                        // Every section `run` reads: robot, dataset, filter, frontend.
                        RunConfig config = loadRunConfig(*file, withProfile(*profile, *overrides));
                        std::cout << runConfigToYaml(config);
                        return 0;
                      }});
}

}  // namespace skidvio::cli
