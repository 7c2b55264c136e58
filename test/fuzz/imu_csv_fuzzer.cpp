// Fuzz target: imu0/data.csv through ImuReader (core/sensor_files.h).
#include "core/sensor_files.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  skidvio::fuzz::readStampedFile<skidvio::ImuReader>(data, size, "data.csv");
  return 0;
}
