#include "tools/cli/commands.h"

#include <iostream>

namespace skidvio::cli {

// Each subcommand's add function, defined in its own file (cli/<name>_command.cpp).
void addCheckConfigCommand(CLI::App& app, Commands& commands);
void addCheckDatasetCommand(CLI::App& app, Commands& commands);
void addCompareCommand(CLI::App& app, Commands& commands);
void addDemoCommand(CLI::App& app, Commands& commands);
void addDoctorCommand(CLI::App& app, Commands& commands);
void addEvalCommand(CLI::App& app, Commands& commands);
void addExportBagCommand(CLI::App& app, Commands& commands);
void addImportBagCommand(CLI::App& app, Commands& commands);
void addMonteCarloCommand(CLI::App& app, Commands& commands);
void addObservabilityCommand(CLI::App& app, Commands& commands);
void addRunCommand(CLI::App& app, Commands& commands);
void addSimulateCommand(CLI::App& app, Commands& commands);

Commands registerCommands(CLI::App& app) {
  Commands commands;
  addCheckConfigCommand(app, commands);
  addCheckDatasetCommand(app, commands);
  addCompareCommand(app, commands);
  addDemoCommand(app, commands);
  addDoctorCommand(app, commands);
  addEvalCommand(app, commands);
  addExportBagCommand(app, commands);
  addImportBagCommand(app, commands);
  addMonteCarloCommand(app, commands);
  addObservabilityCommand(app, commands);
  addRunCommand(app, commands);
  addSimulateCommand(app, commands);
  return commands;
}

int rosbagSupportMissing(const char* command) {
  std::cerr << "skidvio " << command << ": this skidvio was built without ROS1 bag support.\n"
            << "Install the Debian packages (no ROS install is needed):\n"
            << "  apt-get install librosbag-storage-dev libsensor-msgs-dev libnav-msgs-dev libgeographiclib-dev\n"
            << "then re-run cmake and rebuild (scripts/setup.sh does both).\n";
  return 2;
}

const CLI::Validator& digitsOnly() {
  static const CLI::Validator v(
      [](const std::string& text) {
        if (!text.empty() && text.find_first_not_of("0123456789") == std::string::npos) return std::string();
        return "expected a non-negative integer, got '" + text + "'";
      },
      "UINT");
  return v;
}

int runSelected(const Commands& commands) {
  for (const Command& c : commands) {
    if (c.app->parsed()) return c.run();
  }
  return 1;
}

}  // namespace skidvio::cli
