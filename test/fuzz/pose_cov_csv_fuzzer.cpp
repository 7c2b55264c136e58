// Fuzz target: pose_cov.csv through PoseCovReader (core/pose_cov_file.h),
// which returns symmetric covariances with a non-negative diagonal.
#include "core/error.h"
#include "core/pose_cov_file.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using skidvio::fuzz::violated;
  const auto path = skidvio::fuzz::writeInputFile(data, size, "pose_cov.csv");
  try {
    skidvio::PoseCovReader reader(path);
    for (const skidvio::StampedPoseCovariance& c : reader.readAll()) {
      if (!(c.P.diagonal().minCoeff() >= 0.0)) violated("covariance diagonals are >= 0");
      if (c.P != c.P.transpose()) violated("covariances are symmetric");
    }
  } catch (const skidvio::InputError&) {
  }
  return 0;
}
