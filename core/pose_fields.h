#pragma once
/// A pose as 7 consecutive fields "p_x p_y p_z" + a unit quaternion, shared
/// by groundtruth/data.csv (q_w first) and TUM files (q_w last).
#include <cstddef>

#include "core/csv_reader.h"
#include "core/csv_writer.h"
#include "core/pose.h"

namespace skidvio {

enum class QuatOrder {
  kWxyz,  ///< ASL/EuRoC groundtruth: q_w, q_x, q_y, q_z
  kXyzw,  ///< TUM: qx, qy, qz, qw
};

/// A quaternion whose norm is further than this from 1 is rejected rather
/// than normalized (files written with 4 decimals are ~1e-4 off).
constexpr double kMaxQuaternionNormError = 1e-3;

/// Reads position (m) and orientation from fields first..first+6 of row
/// (Hamilton quaternion, normalized). Throws InputError on a bad number or a
/// quaternion norm further than kMaxQuaternionNormError from 1.
Pose parsePoseFields(const CsvRow& row, std::size_t first, QuatOrder order);

/// Writes the 7 fields of T in the given quaternion order.
void addPoseFields(CsvWriter& out, const Pose& T, QuatOrder order);

}  // namespace skidvio
