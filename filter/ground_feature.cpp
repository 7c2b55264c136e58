#include "filter/ground_feature.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace skidvio {

double groundHeight(const Pose& T_G_I, const Pose& T_I_O, const Vec3& p_G_f, Mat16* d_h_d_clone,
                    Mat13* d_h_d_p_G_f, double* horizontal_m) {
  const Mat3 R_I_G = T_G_I.R.transpose();
  const Vec3 p_I_f = R_I_G * (p_G_f - T_G_I.p);
  const Vec3 p_O_f = T_I_O.R.transpose() * (p_I_f - T_I_O.p);
  if (horizontal_m != nullptr) *horizontal_m = p_O_f.head<2>().norm();
  // Row 3 of R_O_I, d p_O_f / d p_I_f.
  const Mat13 e3_R_O_I = T_I_O.R.col(2).transpose();
  if (d_h_d_clone != nullptr) {
    // R = R_hat Exp(dtheta): p_I_f ~= p_I_f + skew(p_I_f) dtheta (msckf_feature_jacobian.h).
    d_h_d_clone->block<1, 3>(0, kPoseRotOffset) = e3_R_O_I * skew(p_I_f);
    d_h_d_clone->block<1, 3>(0, kPosePosOffset) = -e3_R_O_I * R_I_G;
  }
  if (d_h_d_p_G_f != nullptr) *d_h_d_p_G_f = e3_R_O_I * R_I_G;
  return p_O_f.z();
}

double cameraOverGround(const Pose& T_I_O, const Pose& T_I_C) { return (T_I_O.inverse() * T_I_C).p.z(); }

bool groundRowsApply(const GroundFeatureOptions& options, const Pose& T_I_O, const Pose& T_I_C) {
  return options.enabled && cameraOverGround(T_I_O, T_I_C) >= kMinCameraOverGroundM;
}

double groundHeightSigma(const GroundFeatureOptions& o, double horizontal_m) {
  const double d = horizontal_m;
  const double slope = o.sigma_slope * d;
  const double curvature = 0.5 * o.sigma_curvature * d * d;
  return std::sqrt(o.sigma_m * o.sigma_m + slope * slope + curvature * curvature);
}

bool groundRow(const std::vector<CloneObservation>& observations, const std::vector<Pose>* T_G_I_jacobian,
               const Pose& T_I_O, double z_O_ground, const Vec3& p_G_f, const GroundFeatureOptions& options, double sigma_bearing,
               GroundRow* out) {
  if (T_G_I_jacobian != nullptr && T_G_I_jacobian->size() != observations.size())
    throw std::invalid_argument("groundRow: Jacobian poses and observations differ in number");
  // The clone nearest to the feature over the ground: where the robot's plane
  // is the best model of the ground under the feature.
  int nearest = -1;
  double nearest_m = std::numeric_limits<double>::infinity();
  double height = 0.0;
  for (std::size_t k = 0; k < observations.size(); ++k) {
    double horizontal = 0.0;
    const double h = groundHeight(observations[k].T_G_I, T_I_O, p_G_f, nullptr, nullptr, &horizontal);
    if (horizontal < nearest_m) {
      nearest_m = horizontal;
      nearest = static_cast<int>(k);
      height = h;
    }
  }
  if (nearest < 0 || nearest_m > options.max_distance_m || std::abs(height - z_O_ground) > options.max_height_m)
    return false;
  const double sigma = groundHeightSigma(options, nearest_m);
  const double weight = sigma_bearing / sigma;
  const std::size_t k = static_cast<std::size_t>(nearest);
  const Pose& T_jacobian = T_G_I_jacobian != nullptr ? (*T_G_I_jacobian)[k] : observations[k].T_G_I;
  Mat16 H_x;
  Mat13 H_f;
  groundHeight(T_jacobian, T_I_O, p_G_f, &H_x, &H_f);
  out->observation = nearest;
  out->r = weight * (0.0 - (height - z_O_ground));
  out->H_x = weight * H_x;
  out->H_f = weight * H_f;
  out->H_offset = -weight;
  out->height_m = height;
  out->sigma_m = sigma;
  return true;
}

}  // namespace skidvio
