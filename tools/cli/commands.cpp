#include "tools/cli/commands.h"

namespace skidvio::cli {

// Each subcommand's add function, defined in its own file (cli/<name>_command.cpp).
void addCheckConfigCommand(CLI::App& app, Commands& commands);
void addCheckDatasetCommand(CLI::App& app, Commands& commands);
void addCompareCommand(CLI::App& app, Commands& commands);
void addDemoCommand(CLI::App& app, Commands& commands);
void addDoctorCommand(CLI::App& app, Commands& commands);
void addEvalCommand(CLI::App& app, Commands& commands);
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
  addImportBagCommand(app, commands);
  addMonteCarloCommand(app, commands);
  addObservabilityCommand(app, commands);
  addRunCommand(app, commands);
  addSimulateCommand(app, commands);
  return commands;
}

int runSelected(const Commands& commands) {
  for (const Command& c : commands) {
    if (c.app->parsed()) return c.run();
  }
  return 1;
}

}  // namespace skidvio::cli
