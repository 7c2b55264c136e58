#pragma once
/// The wheel-IMU time offset a run's data shows (issue 17): the gyro's yaw
/// rate cross-correlated with the wheels' (tools/doctor/yaw_rate_alignment.h)
/// on the raw stamps, set beside the config's wheels.time_offset_s in the run
/// report, so a wrong or missing offset is seen on every run, not only by
/// `skidvio doctor`.
#include <optional>
#include <vector>

#include "core/dataset.h"
#include "core/sensor_data.h"

#include "tools/run/run_config.h"

namespace skidvio {

struct WheelTimeOffset {
  double measured_s = 0.0;    ///< to add to the wheel stamps (wheels.time_offset_s convention)
  double correlation = 0.0;   ///< of the yaw rates at that offset
  double configured_s = 0.0;  ///< wheels.time_offset_s of the run
  bool reliable = false;      ///< the robot turned enough and the rates agree (correlation >= 0.5)
  /// Measured before the run and used as its wheels.time_offset_s
  /// (wheels.time_offset_from_data); configured_s is then the config's.
  bool applied = false;
  /// Reliable and more than kMaxOffsetDisagreementS from configured_s.
  bool differs() const;
};

/// s: closer than this the yaw rates do not tell the offset better than a
/// configured value (without any lag they scatter by up to ~0.02 s).
constexpr double kMaxOffsetDisagreementS = 0.05;

/// nullopt when the streams are too short or the robot never turned.
std::optional<WheelTimeOffset> measureWheelTimeOffset(const std::vector<ImuSample>& imu,
                                                      const std::vector<WheelSample>& wheels, const RunConfig& config);
/// The same from the dataset's imu0 and wheel0 files, streamed: only the
/// yaw rates' 50 Hz grids are held, not the samples.
std::optional<WheelTimeOffset> measureWheelTimeOffset(const Dataset& dataset, const RunConfig& config);

}  // namespace skidvio
