#include "tools/cli/default_paths.h"

#include <filesystem>

#include "core/error.h"

namespace skidvio::cli {

namespace {
// <folder>/<name> from the working directory, else from the source tree the
// executable was built in; empty when neither exists.
std::string shippedFile(const std::string& folder, const std::string& name) {
  const std::filesystem::path local = std::filesystem::path(folder) / name;
  if (std::filesystem::exists(local)) return local.string();
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto candidate = exe.parent_path().parent_path().parent_path() / folder / name;
    if (std::filesystem::exists(candidate)) return candidate.string();
  }
  return "";
}
}  // namespace

std::string shippedConfigPath(const std::string& name) {
  const std::string path = shippedFile("config", name);
  if (path.empty()) throw InputError("config/" + name, "shipped config not found; give one with --config");
  return path;
}

std::string shippedScriptPath(const std::string& name) { return shippedFile("scripts", name); }

}  // namespace skidvio::cli
