#pragma once
/// Per-keyframe covariance of the estimated pose T_G_O (docs/evaluation.md
/// "pose_cov.csv"), written by `skidvio run` beside trajectory.tum and read by
/// `skidvio eval` for the NEES:
///
///   #timestamp [ns],P00,P01,P02,P03,P04,P05,P11,P12,...,P45,P55
///
/// The 21 entries are the upper triangle, row by row, of the 6x6 covariance
/// of the pose error [dtheta; dp] in core/pose.h's order and convention:
/// R_true = R_est Exp(dtheta) (rad, right perturbation), p_true = p_est + dp
/// (m, in G). Indices 0..2 are dtheta, 3..5 are dp.
#include "core/csv_reader.h"
#include "core/csv_writer.h"
#include "core/stamped_csv.h"
#include "core/pose.h"
#include "core/types.h"

namespace skidvio {

/// Number of stored entries: the upper triangle of a 6x6 matrix.
constexpr int kPoseCovEntries = 21;

struct StampedPoseCovariance {
  TimeNs t_ns = 0;
  Mat6 P = Mat6::Zero();  ///< covariance of [dtheta (rad); dp (m)], symmetric
};

/// Reads 22 columns; every entry finite, the diagonal >= 0 and every
/// correlation |P_ij| <= sqrt(P_ii P_jj) (with a relative tolerance of 1e-6),
/// otherwise InputError "file:line: ...". The lower triangle is mirrored.
struct PoseCovCsvFormat {
  using Sample = StampedPoseCovariance;
  static const CsvLayout& layout();
  static StampedPoseCovariance parse(const CsvRow& row);
  /// Writes the upper triangle of the symmetric part 0.5 (P + P^T).
  static void format(const StampedPoseCovariance& s, CsvWriter& out);
};

using PoseCovReader = StampedCsvReader<PoseCovCsvFormat>;
using PoseCovWriter = StampedCsvWriter<PoseCovCsvFormat>;

}  // namespace skidvio
