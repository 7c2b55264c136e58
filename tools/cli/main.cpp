// skidvio: one executable, one subcommand per job. Each subcommand lives in
// its own file and registers itself through registerCommands (commands.h).
#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>

#include <cstdlib>
#include <exception>
#include <iostream>

#include "tools/cli/commands.h"

int main(int argc, char** argv) {
  // The estimator's budget is one core, and OpenCV's worker threads would
  // spin between calls: OpenCV runs sequentially on the calling thread
  // unless the user sets OPENCV_FOR_THREADS_NUM (docs/outputs.md, Timing).
  if (std::getenv("OPENCV_FOR_THREADS_NUM") == nullptr) cv::setNumThreads(0);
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
