#include "tools/cli/commands.h"

namespace skidvio::cli {

// Each subcommand's add function, defined in its own file (cli/<name>_command.cpp).
// (none yet)

Commands registerCommands(CLI::App& app) {
  Commands commands;
  (void)app;
  return commands;
}

int runSelected(const Commands& commands) {
  for (const Command& c : commands) {
    if (c.app->parsed()) return c.run();
  }
  return 1;
}

}  // namespace skidvio::cli
