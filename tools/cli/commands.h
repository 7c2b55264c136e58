#pragma once
/// The subcommand registry of the skidvio executable. A subcommand file
/// provides `void add<Name>Command(CLI::App& app, Commands& commands)` which
/// creates its CLI::App subcommand and the function that runs it; main only
/// dispatches.
#include <CLI/CLI.hpp>

#include <functional>
#include <vector>

namespace skidvio::cli {

constexpr const char* kVersion = "0.1.0";

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  ///< returns the process exit code
};

using Commands = std::vector<Command>;

/// Adds every subcommand to app.
Commands registerCommands(CLI::App& app);

/// What a bag command (import-bag, export-bag) prints when skidvio was built
/// without the ROS1 bag packages: what to install. Returns exit code 2.
int rosbagSupportMissing(const char* command);

/// For unsigned options (seeds): digits only. CLI11 alone reads "-1" into
/// an unsigned integer as 2^64 - 1.
const CLI::Validator& digitsOnly();

/// Runs the subcommand that was parsed; its exit code.
int runSelected(const Commands& commands);

}  // namespace skidvio::cli
