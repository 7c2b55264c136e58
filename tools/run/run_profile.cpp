#include "tools/run/run_profile.h"

#include "core/error.h"

namespace skidvio {

const std::vector<RunProfile>& runProfiles() {
  // low-cpu: chosen by CPU per second of data against drift on rendered
  // images and over seeds (docs/config.md "Profiles"): fewer keyframes
  // (every decoded image and every update is per keyframe) and a cheaper
  // KLT. The window and the MSCKF features stay: 12 clones and 25 features
  // halved the estimator's cost but doubled the drift on images. The
  // tracked features stay too (150): 80 cost 1.35x-1.8x the default's drift
  // once the KLT was our own (session 13), for 1-2 ms/s.
  static const std::vector<RunProfile> profiles = {
      {"default", "the shipped defaults", {}},
      {"low-cpu",
       "about half the CPU per second of data, for small onboard computers",
       {
           "filter.keyframe.min_translation_m=0.4",
           "filter.keyframe.min_rotation_deg=6",
           "frontend.klt_window_px=11",
           "frontend.klt_pyramid_levels=3",
       }},
  };
  return profiles;
}

std::string runProfileNames() {
  std::string names;
  for (const RunProfile& p : runProfiles()) names += (names.empty() ? "" : ", ") + p.name;
  return names;
}

std::vector<std::string> withProfile(const std::string& name, const std::vector<std::string>& overrides,
                                     const std::string& option) {
  for (const RunProfile& p : runProfiles()) {
    if (p.name != name) continue;
    std::vector<std::string> all = p.overrides;
    all.insert(all.end(), overrides.begin(), overrides.end());
    return all;
  }
  throw InputError(option, "unknown profile '" + name + "' (valid: " + runProfileNames() + ")");
}

}  // namespace skidvio
