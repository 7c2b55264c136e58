#pragma once
/// Where the robot stood still (docs/doctor.md "Still periods"), tested over
/// a sliding window: both tracks near zero by the wheel part of the filter's
/// own test (filter/still_detector.h), and the IMU quiet, either by the
/// filter's thresholds or relative to the motion (the accelerometer's
/// spread within a window far below its spread in motion): a real robot at
/// rest may rock or hum above the filter's fixed gyro threshold, and the
/// doctor should still measure it there, and say that the filter will not
/// see a stop.
#include <vector>

#include "core/sensor_data.h"
#include "filter/still_detector.h"

namespace skidvio {

struct StillPeriodOptions {
  StillDetectorOptions detector;  ///< the filter's test of one window
  double window_s = 0.5;          ///< s, window of one test (the filter's still window)
  double step_s = 0.1;            ///< s, the window slides by this
  double min_duration_s = 1.0;    ///< s, shorter still periods are not kept
  /// A window's accelerometer spread (rms of |a_m - window mean|) below this
  /// share of its median over the moving windows counts as quiet.
  double quiet_accel_ratio = 0.25;
  /// s cut from both ends: the windows' union reaches into the start and the
  /// end of the motion by up to the window's recent part.
  double trim_s = 0.1;
};

struct StillPeriod {
  TimeNs begin_ns = 0;
  TimeNs end_ns = 0;
  /// Share of its windows that the filter's own test (IMU thresholds
  /// included) calls still: below 1, zero-velocity updates miss part of it.
  double filter_still_share = 1.0;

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
