#pragma once
/// A trajectory's pose at an arbitrary time, between its samples
/// (docs/evaluation.md "Interpolation"): positions linearly, rotations along
/// the geodesic, R(s) = R_0 Exp(s Log(R_0^T R_1)). Used where a metric needs
/// the estimate or the truth at the other's stamps (GPS RMSE, NEES).
#include <limits>
#include <optional>
#include <vector>

#include "core/sensor_data.h"

namespace skidvio {

/// The pose of `trajectory` (sorted by strictly increasing time) at t_ns, or
/// nothing when t_ns is outside [first, last] stamp or the two samples around
/// it are more than max_gap_s apart. A stamp equal to a sample's gives that
/// sample exactly.
std::optional<Pose> interpolatePose(const std::vector<StampedPose>& trajectory, TimeNs t_ns,
                                    double max_gap_s = std::numeric_limits<double>::infinity());

/// Same for the position only (linear interpolation of p).
std::optional<Vec3> interpolatePosition(const std::vector<StampedPose>& trajectory, TimeNs t_ns,
                                        double max_gap_s = std::numeric_limits<double>::infinity());

}  // namespace skidvio
