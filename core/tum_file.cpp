#include "core/tum_file.h"

#include "core/pose_fields.h"

namespace skidvio {

const CsvLayout& TumFormat::layout() {
  static const CsvLayout kLayout{"# timestamp[s] x y z qx qy qz qw", {8}, FieldSeparator::kWhitespace, false};
  return kLayout;
}

StampedPose TumFormat::parse(const CsvRow& row) {
  StampedPose s;
  s.t_ns = row.timestampSeconds(0);
  s.T = parsePoseFields(row, 1, QuatOrder::kXyzw);
  return s;
}

void TumFormat::format(const StampedPose& s, CsvWriter& out) {
  out.addSeconds(s.t_ns);
  addPoseFields(out, s.T, QuatOrder::kXyzw);
}

}  // namespace skidvio
