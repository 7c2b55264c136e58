// Fuzz target: wheel0/data.csv through WheelReader (core/sensor_files.h).
#include "core/sensor_files.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  skidvio::fuzz::readStampedFile<skidvio::WheelReader>(data, size, "data.csv");
  return 0;
}
