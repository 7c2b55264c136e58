// Fuzz target: gps0/data.csv through GpsReader (core/sensor_files.h): stamps
// strictly increasing, positions finite.
#include "core/sensor_files.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  skidvio::fuzz::readStampedFile<skidvio::GpsReader>(data, size, "data.csv", [](const skidvio::GpsSample& s) {
    if (!s.p_G.allFinite()) skidvio::fuzz::violated("positions are finite");
  });
  return 0;
}
