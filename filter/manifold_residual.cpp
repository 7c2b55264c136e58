#include "filter/manifold_residual.h"

namespace skidvio {

ManifoldResidual manifoldResidual(const Pose& T_G_I, const Pose& T_I_O, const Vec6& m, const ManifoldAnchor& anchor,
                                  bool with_jacobians) {
  const Pose T_G_O = T_G_I * T_I_O;
  const Vec3 q = anchor.toAnchor(T_G_O.p);
  const Vec2 s = q.head<2>();
  const Vec3 e3 = Vec3::UnitZ();
  const Vec3 n = T_G_O.R * e3;  // the robot's z axis in G

  Mat13 dMp_dq;
  Mat16 dMp_dm;
  Mat32 dg_ds;
  Mat36 dg_dm;
  const Vec3 g = manifoldGradient(m, s, &dg_ds, &dg_dm);
  const double g_norm = g.norm();  // >= 1: g_z = 1
  const Vec3 g_hat = g / g_norm;
  const Vec3 cross = n.cross(g_hat);

  ManifoldResidual out;
  out.r(ManifoldRow::kPosition) = manifoldValue(m, q, &dMp_dq, &dMp_dm);
  out.r.segment<2>(ManifoldRow::kNormal) = cross.head<2>();
  if (!with_jacobians) return out;

  constexpr int rot = kPoseRotOffset, pos = kPosePosOffset;
  // Clone error -> O pose: R_G_O -> R_G_O Exp(R_O_I dtheta), p_G_O -> p_G_O + dp - R_G_I [p_I_O]x dtheta.
  Mat36 dq_dclone;
  dq_dclone.block<3, 3>(0, rot) = -T_G_I.R * skew(T_I_O.p);
  dq_dclone.block<3, 3>(0, pos) = Mat3::Identity();
  // n -> R_G_O Exp(phi) e3 ~ n - R_G_O [e3]x phi,  phi = R_O_I dtheta.
  Mat36 dn_dclone = Mat36::Zero();
  dn_dclone.block<3, 3>(0, rot) = -T_G_O.R * skew(e3) * T_I_O.R.transpose();
  // d g_hat = (I - g_hat g_hat^T) / |g| dg.
  const Mat3 dghat_dg = (Mat3::Identity() - g_hat * g_hat.transpose()) / g_norm;
  // d (n x g_hat) = -[g_hat]x dn + [n]x d g_hat.
  const Mat3 dcross_dghat = skew(n);
  const Mat36 dg_dclone = dg_ds * dq_dclone.topRows<2>();
  const Mat36 dcross_dclone = -skew(g_hat) * dn_dclone + dcross_dghat * dghat_dg * dg_dclone;
  const Mat36 dcross_dm = dcross_dghat * dghat_dg * dg_dm;

  out.H_clone.row(ManifoldRow::kPosition) = dMp_dq * dq_dclone;
  out.H_clone.middleRows<2>(ManifoldRow::kNormal) = dcross_dclone.topRows<2>();
  out.H_m.row(ManifoldRow::kPosition) = dMp_dm;
  out.H_m.middleRows<2>(ManifoldRow::kNormal) = dcross_dm.topRows<2>();
  return out;
}

}  // namespace skidvio
