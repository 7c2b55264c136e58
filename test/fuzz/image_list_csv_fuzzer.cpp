// Fuzz target: the image list cam0/data.csv through ImageListReader
// (core/sensor_files.h); every entry must name a file (non-empty).
#include "core/error.h"
#include "core/sensor_files.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = skidvio::fuzz::writeInputFile(data, size, "data.csv");
  try {
    skidvio::ImageListReader reader(path);
    for (const skidvio::ImageEntry& image : reader.readAll())
      if (image.filename.empty()) skidvio::fuzz::violated("image filenames are non-empty");
  } catch (const skidvio::InputError&) {
  }
  return 0;
}
