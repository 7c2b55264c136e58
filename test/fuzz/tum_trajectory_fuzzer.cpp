// Fuzz target: a TUM trajectory through TumReader (core/tum_file.h): stamps
// strictly increasing, positions finite, rotations orthonormal (the
// quaternion is normalized on read).
#include "core/tum_file.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  skidvio::fuzz::readStampedFile<skidvio::TumReader>(data, size, "trajectory.tum",
                                                     [](const skidvio::StampedPose& s) { skidvio::fuzz::checkPose(s.T); });
  return 0;
}
