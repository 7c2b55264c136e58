#pragma once
/// Order and moment statistics of a sample of numbers, for the doctor's
/// measurements (docs/doctor.md).
#include <vector>

namespace skidvio {

/// Arithmetic mean; NaN for an empty sample.
double meanOf(const std::vector<double>& values);

/// Sample standard deviation (n - 1); 0 for fewer than two values.
double stdOf(const std::vector<double>& values);

/// The q-quantile (q in [0, 1]) with linear interpolation between order
/// statistics (type 7, as numpy's default); NaN for an empty sample.
double quantileOf(std::vector<double> values, double q);

inline double medianOf(const std::vector<double>& values) { return quantileOf(values, 0.5); }

}  // namespace skidvio
