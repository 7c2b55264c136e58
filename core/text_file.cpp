#include "core/text_file.h"

#include <fstream>
#include <stdexcept>

namespace skidvio {

void writeTextFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": write failed (disk full?)");
}

}  // namespace skidvio
