// Fuzz target: groundtruth/data.csv through GroundtruthReader
// (core/sensor_files.h): stamps strictly increasing, positions finite,
// rotations orthonormal (the quaternion is normalized on read).
#include "core/sensor_files.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  skidvio::fuzz::readStampedFile<skidvio::GroundtruthReader>(
      data, size, "data.csv", [](const skidvio::StampedPose& s) { skidvio::fuzz::checkPose(s.T); });
  return 0;
}
