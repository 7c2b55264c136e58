#include "core/pose.h"

namespace skidvio {

Pose boxplus(const Pose& T, const Vec6& delta) {
  return Pose(T.R * Exp(delta.segment<3>(kPoseRotOffset)), T.p + delta.segment<3>(kPosePosOffset));
}

Vec6 boxminus(const Pose& T1, const Pose& T0) {
  Vec6 d;
  d.segment<3>(kPoseRotOffset) = Log(T0.R.transpose() * T1.R);
  d.segment<3>(kPosePosOffset) = T1.p - T0.p;
  return d;
}

}  // namespace skidvio
