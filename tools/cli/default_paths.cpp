#include "tools/cli/default_paths.h"

#include <filesystem>

#include "core/error.h"

namespace skidvio::cli {

std::string shippedConfigPath(const std::string& name) {
  const std::filesystem::path local = std::filesystem::path("config") / name;
  if (std::filesystem::exists(local)) return local.string();
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto candidate = exe.parent_path().parent_path().parent_path() / "config" / name;
    if (std::filesystem::exists(candidate)) return candidate.string();
  }
  throw InputError(local.string(), "shipped config not found; give one with --config");
}

}  // namespace skidvio::cli
