#include "core/pose_fields.h"

#include <cmath>
#include <string>

namespace skidvio {

Pose parsePoseFields(const CsvRow& row, std::size_t first, QuatOrder order) {
  const Vec3 p(row.real(first, "p_x"), row.real(first + 1, "p_y"), row.real(first + 2, "p_z"));
  const std::size_t q0 = first + 3;
  const bool w_first = order == QuatOrder::kWxyz;
  const double w = row.real(w_first ? q0 : q0 + 3, "q_w");
  const std::size_t xyz = w_first ? q0 + 1 : q0;
  const Quat q(w, row.real(xyz, "q_x"), row.real(xyz + 1, "q_y"), row.real(xyz + 2, "q_z"));
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > kMaxQuaternionNormError) {
    row.fail("expected a unit quaternion (|norm - 1| <= " + std::to_string(kMaxQuaternionNormError) + "), got norm " +
             std::to_string(norm));
  }
  return Pose(q.normalized(), p);
}

void addPoseFields(CsvWriter& out, const Pose& T, QuatOrder order) {
  const Quat q(T.R);
  out.addReal(T.p.x()).addReal(T.p.y()).addReal(T.p.z());
  if (order == QuatOrder::kWxyz) out.addReal(q.w());
  out.addReal(q.x()).addReal(q.y()).addReal(q.z());
  if (order == QuatOrder::kXyzw) out.addReal(q.w());
}

}  // namespace skidvio
