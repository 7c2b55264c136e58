#pragma once
/// Running the built skidvio executable (SKIDVIO_EXECUTABLE, from CMake)
/// through the shell, for the tests of the command line.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace skidvio::test {

struct SkidvioResult {
  int exit_code = -1;  ///< -1 when the process was ended by a signal
  std::string output;  ///< stdout and stderr together
};

inline std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

/// Runs `skidvio ARGS` in `cwd` with no standard input; its exit code and output.
/// In a cross build through the emulator (SKIDVIO_EMULATOR, test/CMakeLists.txt):
/// the shell cannot start an aarch64 binary by itself.
inline SkidvioResult runSkidvio(const std::string& args, const std::filesystem::path& cwd) {
  const std::string emulator = SKIDVIO_EMULATOR;
  const std::string command = "cd " + quoted(cwd) + " && " + (emulator.empty() ? "" : emulator + " ") +
                              quoted(SKIDVIO_EXECUTABLE) + " " + args + " </dev/null 2>&1";
  SkidvioResult r;
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) r.output.append(buffer, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace skidvio::test
