// Fuzz target: cam0/tracks.csv through TracksReader (core/tracks_file.h),
// which promises frames in strictly increasing time, each with at least one
// feature and unique feature ids.
#include <unordered_set>

#include "core/error.h"
#include "core/tracks_file.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using skidvio::fuzz::violated;
  const auto path = skidvio::fuzz::writeInputFile(data, size, "tracks.csv");
  try {
    skidvio::TracksReader reader(path);
    skidvio::FeatureFrame frame;
    bool first = true;
    skidvio::TimeNs last = 0;
    while (reader.next(frame)) {
      if (frame.features.empty()) violated("a frame has features");
      if (!first && frame.t_ns <= last) violated("frame timestamps strictly increase");
      std::unordered_set<std::int64_t> ids;
      for (const skidvio::FeatureObservation& f : frame.features)
        if (!ids.insert(f.feature_id).second) violated("feature ids are unique within a frame");
      first = false;
      last = frame.t_ns;
    }
  } catch (const skidvio::InputError&) {
  }
  return 0;
}
