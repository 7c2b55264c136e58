#include "filter/msckf_feature_jacobian.h"

#include <stdexcept>
#include <string>

namespace skidvio {

Vec2 projectIntoClone(const Pose& T_G_I, const Pose& T_I_C, const Vec3& p_G_f, Mat26* d_xy_d_clone,
                      Mat23* d_xy_d_p_G_f, double* depth) {
  const Mat3 R_I_G = T_G_I.R.transpose();
  const Mat3 R_C_I = T_I_C.R.transpose();
  const Vec3 p_I_f = R_I_G * (p_G_f - T_G_I.p);
  const Vec3 p_C_f = R_C_I * (p_I_f - T_I_C.p);
  const double inv_z = 1.0 / p_C_f.z();
  const Vec2 xy(p_C_f.x() * inv_z, p_C_f.y() * inv_z);
  if (depth != nullptr) *depth = p_C_f.z();
  if (d_xy_d_clone != nullptr || d_xy_d_p_G_f != nullptr) {
    Mat23 d_xy_d_pC;
    d_xy_d_pC << inv_z, 0.0, -xy.x() * inv_z,
                 0.0, inv_z, -xy.y() * inv_z;
    const Mat23 d_xy_d_pI = d_xy_d_pC * R_C_I;
    const Mat23 d_xy_d_pG = d_xy_d_pI * R_I_G;
    if (d_xy_d_clone != nullptr) {
      // R = R_hat Exp(dtheta): p_I_f = Exp(-dtheta) R_hat^T (p_G_f - p) ~= p_I_f + skew(p_I_f) dtheta.
      d_xy_d_clone->block<2, 3>(0, kPoseRotOffset) = d_xy_d_pI * skew(p_I_f);
      d_xy_d_clone->block<2, 3>(0, kPosePosOffset) = -d_xy_d_pG;
    }
    if (d_xy_d_p_G_f != nullptr) *d_xy_d_p_G_f = d_xy_d_pG;
  }
  return xy;
}

bool computeFeatureJacobian(const std::vector<CloneObservation>& observations, const Pose& T_I_C,
                            const Vec3& p_G_f, FeatureJacobian* out, const std::vector<Pose>* T_G_I_fej) {
  const int n = static_cast<int>(observations.size());
  if (n == 0) throw std::invalid_argument("computeFeatureJacobian: no observations");
  if (n > kMaxFeatureObservations)
    throw std::invalid_argument("computeFeatureJacobian: " + std::to_string(n) + " observations, more than " +
                                std::to_string(kMaxFeatureObservations));
  if (T_G_I_fej != nullptr && static_cast<int>(T_G_I_fej->size()) != n) {
    throw std::invalid_argument("computeFeatureJacobian: " + std::to_string(T_G_I_fej->size()) +
                                " FEJ poses for " + std::to_string(n) + " observations");
  }
  // Filled aside: `out` stays unchanged when the feature is behind a camera.
  FeatureJacobian J;
  auto& r = J.r;
  auto& H_x = J.H_x;
  auto& H_f = J.H_f;
  r.resize(2 * n);
  H_x.resize(2 * n, kPoseDim);
  H_f.resize(2 * n, 3);
  for (int k = 0; k < n; ++k) {
    const CloneObservation& obs = observations[static_cast<std::size_t>(k)];
    double depth = 0.0;
    Mat26 H_clone;
    Mat23 H_point;
    if (T_G_I_fej == nullptr) {
      const Vec2 h = projectIntoClone(obs.T_G_I, T_I_C, p_G_f, &H_clone, &H_point, &depth);
      if (!(depth > 0.0)) return false;
      r.segment<2>(2 * k) = obs.xy - h;
    } else {
      const Vec2 h = projectIntoClone(obs.T_G_I, T_I_C, p_G_f, nullptr, nullptr, &depth);
      if (!(depth > 0.0)) return false;
      r.segment<2>(2 * k) = obs.xy - h;
      projectIntoClone((*T_G_I_fej)[static_cast<std::size_t>(k)], T_I_C, p_G_f, &H_clone, &H_point, &depth);
      if (!(depth > 0.0)) return false;
    }
    H_x.middleRows<2>(2 * k) = H_clone;
    H_f.middleRows<2>(2 * k) = H_point;
  }
  *out = J;
  return true;
}

MatX FeatureJacobian::denseHx() const {
  const Eigen::Index n = H_x.rows() / 2;
  MatX H = MatX::Zero(r.size(), kPoseDim * n);
  for (Eigen::Index k = 0; k < n; ++k) H.block<2, kPoseDim>(2 * k, kPoseDim * k) = H_x.middleRows<2>(2 * k);
  if (hasGroundRow()) H.block<1, kPoseDim>(2 * n, kPoseDim * ground_observation) = ground_H_x;
  return H;
}

void appendGroundRow(const GroundRow& row, FeatureJacobian* fj) {
  const int n = fj->observations();
  if (fj->hasGroundRow() || fj->r.size() != 2 * n || fj->H_f.rows() != 2 * n)
    throw std::invalid_argument("appendGroundRow: the feature has a ground row already or inconsistent rows");
  if (row.observation < 0 || row.observation >= n)
    throw std::invalid_argument("appendGroundRow: observation " + std::to_string(row.observation) + " of " +
                                std::to_string(n));
  fj->r.conservativeResize(2 * n + 1);
  fj->r(2 * n) = row.r;
  fj->H_f.conservativeResize(2 * n + 1, 3);
  fj->H_f.row(2 * n) = row.H_f;
  fj->ground_observation = row.observation;
  fj->ground_H_x = row.H_x;
  fj->ground_H_offset = row.H_offset;
}

void removeGroundRow(FeatureJacobian* fj) {
  if (!fj->hasGroundRow()) return;
  const Eigen::Index rows = 2 * fj->observations();
  fj->r.conservativeResize(rows);
  fj->H_f.conservativeResize(rows, 3);
  fj->ground_observation = -1;
  fj->ground_H_x.setZero();
  fj->ground_H_offset = 0.0;
}

}  // namespace skidvio
