#pragma once
/// Writing a whole text file with every failure reported: a full disk or a
/// read-only folder must not give a run that exits 0 with a missing report.
#include <filesystem>
#include <string>

namespace skidvio {

/// Writes `text` to `path` (replacing it); std::runtime_error naming the
/// path when it cannot be opened, written or closed.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

}  // namespace skidvio
