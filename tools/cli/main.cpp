// skidvio: one executable, one subcommand per job. Each subcommand lives in
// its own file and registers itself through registerCommands (commands.h).
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "tools/cli/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"skidvio: visual-inertial-wheel localization for skid-steering robots"};
  app.set_version_flag("--version", std::string("skidvio ") + skidvio::cli::kVersion);
  const skidvio::cli::Commands commands = skidvio::cli::registerCommands(app);
  app.require_subcommand(commands.empty() ? 0 : 1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return skidvio::cli::runSelected(commands);
  } catch (const std::exception& e) {
    std::cerr << "skidvio: error: " << e.what() << "\n";
    return 2;
  }
}
