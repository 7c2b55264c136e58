#pragma once
/// Overlapping Allan deviation of a rate signal (IEEE Std 952, annex C;
/// docs/doctor.md "Allan deviation"): for white noise of density N it falls
/// as N / sqrt(tau) (slope -1/2 on log-log axes), so N is read at tau = 1 s;
/// its minimum bounds the bias instability.
#include <vector>

#include "core/types.h"

namespace skidvio {

struct AllanCurve {
  std::vector<double> tau_s;  ///< cluster times, increasing
  std::vector<Vec3> adev;     ///< per axis, in the rate's unit
};

/// Overlapping Allan deviation of the 3-axis rate `samples` taken every dt_s,
/// at cluster sizes m = 1 .. samples/2, about `points_per_decade` of them per
/// decade of tau (log-spaced, each m once). Empty with fewer than 4 samples.
AllanCurve overlappingAllanDeviation(const std::vector<Vec3>& samples, double dt_s, int points_per_decade = 10);

/// Least-squares slope of log(adev[axis]) over log(tau) for tau in
/// [tau_min_s, tau_max_s]; NaN with fewer than two points there.
double allanLogLogSlope(const AllanCurve& curve, int axis, double tau_min_s, double tau_max_s);

/// The curve of `axis` at tau_s, interpolated on log-log axes; NaN outside it.
double allanDeviationAt(const AllanCurve& curve, int axis, double tau_s);

}  // namespace skidvio
