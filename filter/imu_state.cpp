#include "filter/imu_state.h"

namespace skidvio {

ImuState boxplus(const ImuState& x, const Vec15& delta) {
  ImuState out;
  out.R_G_I = x.R_G_I * Exp(delta.segment<3>(ImuErr::kTheta));
  out.p_G_I = x.p_G_I + delta.segment<3>(ImuErr::kPos);
  out.v_G_I = x.v_G_I + delta.segment<3>(ImuErr::kVel);
  out.b_g = x.b_g + delta.segment<3>(ImuErr::kBg);
  out.b_a = x.b_a + delta.segment<3>(ImuErr::kBa);
  return out;
}

Vec15 boxminus(const ImuState& x1, const ImuState& x0) {
  Vec15 d;
  d.segment<3>(ImuErr::kTheta) = Log(Mat3(x0.R_G_I.transpose() * x1.R_G_I));
  d.segment<3>(ImuErr::kPos) = x1.p_G_I - x0.p_G_I;
  d.segment<3>(ImuErr::kVel) = x1.v_G_I - x0.v_G_I;
  d.segment<3>(ImuErr::kBg) = x1.b_g - x0.b_g;
  d.segment<3>(ImuErr::kBa) = x1.b_a - x0.b_a;
  return d;
}

}  // namespace skidvio
