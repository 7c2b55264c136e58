#include "core/pose_cov_file.h"

#include <cmath>
#include <string>

namespace skidvio {
namespace {

std::string entryName(int i, int j) { return "P" + std::to_string(i) + std::to_string(j); }

std::string makeHeader() {
  std::string header = "#timestamp [ns]";
  for (int i = 0; i < kPoseDim; ++i) {
    for (int j = i; j < kPoseDim; ++j) header += "," + entryName(i, j);
  }
  return header;
}

}  // namespace

const CsvLayout& PoseCovCsvFormat::layout() {
  static const CsvLayout kLayout{makeHeader(), {1 + kPoseCovEntries}};
  return kLayout;
}

StampedPoseCovariance PoseCovCsvFormat::parse(const CsvRow& row) {
  StampedPoseCovariance s;
  s.t_ns = row.timestampNs(0);
  std::size_t column = 1;
  for (int i = 0; i < kPoseDim; ++i) {
    for (int j = i; j < kPoseDim; ++j) {
      const std::string name = entryName(i, j);
      const double value = row.real(column++, name.c_str());
      s.P(i, j) = value;
      s.P(j, i) = value;
    }
  }
  for (int i = 0; i < kPoseDim; ++i) {
    if (s.P(i, i) < 0.0) {
      row.fail("expected a non-negative variance " + entryName(i, i) + ", got " + std::to_string(s.P(i, i)));
    }
  }
  for (int i = 0; i < kPoseDim; ++i) {
    for (int j = i + 1; j < kPoseDim; ++j) {
      const double bound = std::sqrt(s.P(i, i) * s.P(j, j));
      if (std::abs(s.P(i, j)) > bound * (1.0 + 1e-6) + 1e-300) {
        row.fail("covariance " + entryName(i, j) + " = " + std::to_string(s.P(i, j)) +
                 " exceeds sqrt(" + entryName(i, i) + " * " + entryName(j, j) + ") = " + std::to_string(bound) +
                 " (not a covariance matrix)");
      }
    }
  }
  return s;
}

void PoseCovCsvFormat::format(const StampedPoseCovariance& s, CsvWriter& out) {
  out.addInt(s.t_ns);
  for (int i = 0; i < kPoseDim; ++i) {
    for (int j = i; j < kPoseDim; ++j) out.addReal(0.5 * (s.P(i, j) + s.P(j, i)));
  }
}

}  // namespace skidvio
