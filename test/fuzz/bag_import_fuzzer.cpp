// Fuzz target: a ROS1 bag file through importBag (tools/bag/bag_importer.h),
// topics detected by type, into a fresh dataset folder. Any damage must end
// in InputError naming the bag, never a crash inside rosbag.
#include "core/error.h"
#include "fuzz/fuzz_input.h"
#include "tools/bag/bag_importer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = skidvio::fuzz::writeInputFile(data, size, "input.bag");
  const auto out = skidvio::fuzz::scratchDir() / "dataset";
  std::filesystem::remove_all(out);
  skidvio::bag::BagImportOptions options;
  // Both wheel message types convert: JointState needs a radius, Odometry b_eff.
  options.wheel_radius = 0.1;
  options.effective_track_width = 0.5;
  try {
    skidvio::bag::importBag(path.string(), options, out);
  } catch (const skidvio::InputError& e) {
    if (e.file() != path.string()) {
      std::fprintf(stderr, "%s\n", e.what());
      skidvio::fuzz::violated("a bag import error names the bag");
    }
  }
  return 0;
}
