#pragma once
/// Trajectories in TUM format: one pose T_G_O a line,
///
///   timestamp[s] x y z qx qy qz qw
///
/// separated by any spaces or tabs, `#` lines are comments, no header.
/// Timestamps are read from their decimal digits exactly to ns and written
/// with 9 decimals, so ns survive a round trip; the quaternion is normalized
/// on read and rejected if its norm is far from 1 (pose_fields.h).
#include "core/csv_reader.h"
#include "core/csv_writer.h"
#include "core/sensor_data.h"
#include "core/stamped_csv.h"

namespace skidvio {

struct TumFormat {
  using Sample = StampedPose;
  static const CsvLayout& layout();  ///< header: the comment "# timestamp[s] x y z qx qy qz qw"
  static StampedPose parse(const CsvRow& row);
  static void format(const StampedPose& s, CsvWriter& out);
};

using TumReader = StampedCsvReader<TumFormat>;
using TumWriter = StampedCsvWriter<TumFormat>;

}  // namespace skidvio
