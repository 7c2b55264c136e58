#pragma once
/// Where the robot stood still (docs/doctor.md "Still periods"): both tracks
/// near zero and the IMU quiet, by the filter's own test (filter/still_detector.h)
/// over a sliding window, so the doctor measures at rest exactly where the
/// filter will make zero-velocity updates.
#include <vector>

#include "core/sensor_data.h"
#include "filter/still_detector.h"

namespace skidvio {

struct StillPeriodOptions {
  StillDetectorOptions detector;  ///< the filter's test of one window
  double window_s = 0.5;          ///< s, window of one test (the filter's still window)
  double step_s = 0.1;            ///< s, the window slides by this
  double min_duration_s = 1.0;    ///< s, shorter still periods are not kept
  /// s cut from both ends: the windows' union reaches into the start and the
  /// end of the motion by up to the window's recent part.
  double trim_s = 0.1;
};

struct StillPeriod {
  TimeNs begin_ns = 0;
  TimeNs end_ns = 0;
  double durationS() const { return toSeconds(end_ns - begin_ns); }
  bool contains(TimeNs t_ns) const { return t_ns >= begin_ns && t_ns <= end_ns; }
};

/// The still periods of the data, in time order. Both streams must be sorted
/// by strictly increasing time.
std::vector<StillPeriod> findStillPeriods(const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels,
                                          const StillPeriodOptions& options);

/// Whether t_ns lies in any of `periods`.
bool inStillPeriod(const std::vector<StillPeriod>& periods, TimeNs t_ns);

}  // namespace skidvio
