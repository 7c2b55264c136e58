// Fuzz target: a TUM trajectory through TumReader (core/tum_file.h), whose
// rotations come back orthonormal (the quaternion is normalized on read).
#include "core/error.h"
#include "core/tum_file.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = skidvio::fuzz::writeInputFile(data, size, "trajectory.tum");
  try {
    skidvio::TumReader reader(path);
    for (const skidvio::StampedPose& pose : reader.readAll())
      if (!((pose.T.R.transpose() * pose.T.R - skidvio::Mat3::Identity()).norm() < 1e-9))
        skidvio::fuzz::violated("rotations are orthonormal");
  } catch (const skidvio::InputError&) {
  }
  return 0;
}
