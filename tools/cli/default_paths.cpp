#include "tools/cli/default_paths.h"

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "core/error.h"

namespace skidvio::cli {

namespace {
// <folder>/<name> from, in order: $SKIDVIO_DATA_DIR; the working directory;
// an installed tree (<prefix>/bin/skidvio -> <prefix>/share/skidvio/); the
// source tree this executable was built from (any build folder); empty when
// none has it.
std::string shippedFile(const std::string& folder, const std::string& name) {
  std::vector<std::filesystem::path> roots;
  if (const char* data_dir = std::getenv("SKIDVIO_DATA_DIR")) roots.emplace_back(data_dir);
  roots.emplace_back(".");
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) roots.push_back(exe.parent_path().parent_path() / "share" / "skidvio");
#ifdef SKIDVIO_SOURCE_DIR
  roots.emplace_back(SKIDVIO_SOURCE_DIR);
#endif
  for (const std::filesystem::path& root : roots) {
    const std::filesystem::path candidate = root / folder / name;
    if (std::filesystem::exists(candidate, ec)) return root == "." ? (std::filesystem::path(folder) / name).string()
                                                                    : candidate.string();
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
