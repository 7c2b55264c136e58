#include "tools/ba/ba_config.h"

namespace skidvio {

const EnumNames<EstimatorKind>& estimatorKindNames() {
  static const EnumNames<EstimatorKind> names = {{"filter", EstimatorKind::kFilter}, {"ba", EstimatorKind::kBa}};
  return names;
}

const EnumNames<ba::RobustLoss>& robustLossNames() {
  static const EnumNames<ba::RobustLoss> names = {
      {"none", ba::RobustLoss::kNone}, {"huber", ba::RobustLoss::kHuber}, {"cauchy", ba::RobustLoss::kCauchy}};
  return names;
}

void readBaOptions(ConfigReader& in, ba::BaOptions& o) {
  in.readInRange("window_keyframes", o.window_keyframes, 2, 1000);
  in.readInRange("max_iterations", o.max_iterations, 1, 1000);
  in.read("sparse_schur", o.sparse_schur);
  in.readEnum("reprojection_loss", o.reprojection_loss, robustLossNames());
  in.readPositive("reprojection_loss_px", o.reprojection_loss_px);
  in.readEnum("odometry_loss", o.odometry_loss, robustLossNames());
  in.readPositive("odometry_loss_sigma", o.odometry_loss_sigma);
  in.read("odometry_gate", o.odometry_gate);
  in.readEnum("xi_walk_loss", o.xi_walk_loss, robustLossNames());
  in.readPositive("xi_walk_loss_sigma", o.xi_walk_loss_sigma);
  in.readNonNegative("odometry_floor_sigma", o.odometry_floor_sigma);
  in.readPositive("still_keyframe_interval_s", o.still_keyframe_interval_s);
  in.read("landmark_bearing", o.landmark_bearing);
  in.readInRange("min_observations", o.min_observations, 2, 1000);
  in.readPositive("max_reprojection_error_px", o.max_reprojection_error_px);
  in.readPositive("relinearize_gyro_bias", o.relinearize_gyro_bias);
  in.readPositive("relinearize_accel_bias", o.relinearize_accel_bias);
  in.readPositive("relinearize_xi", o.relinearize_xi);
  in.read("prior_fej", o.prior_fej);
  in.read("covariance", o.covariance);
}

void writeBaOptions(ConfigWriter& out, const ba::BaOptions& o) {
  out.write("window_keyframes", o.window_keyframes, "keyframes in the sliding window");
  out.write("max_iterations", o.max_iterations, "Levenberg-Marquardt iterations per keyframe");
  out.write("sparse_schur", o.sparse_schur, "sparse (true) or dense Cholesky of the reduced camera system");
  out.writeEnum("reprojection_loss", o.reprojection_loss, robustLossNames(), "none | huber | cauchy");
  out.write("reprojection_loss_px", o.reprojection_loss_px, "px");
  out.writeEnum("odometry_loss", o.odometry_loss, robustLossNames(), "none | huber | cauchy");
  out.write("odometry_loss_sigma", o.odometry_loss_sigma, "sigmas of the whitened residual");
  out.write("odometry_gate", o.odometry_gate, "take out the newest odometry factor beyond the filter's gate, solve again");
  out.writeEnum("xi_walk_loss", o.xi_walk_loss, robustLossNames(), "none | huber | cauchy");
  out.write("xi_walk_loss_sigma", o.xi_walk_loss_sigma, "sigmas of the whitened xi walk");
  out.write("odometry_floor_sigma", o.odometry_floor_sigma, "m and rad, added to every component of the odometry covariance");
  out.write("still_keyframe_interval_s", o.still_keyframe_interval_s,
            "s between the keyframes of a parked robot (at most filter.keyframe.max_still_interval_s)");
  out.write("landmark_bearing", o.landmark_bearing, "estimate the host bearing too ([alpha, beta, rho]), not rho alone");
  out.write("min_observations", o.min_observations, "keyframe observations before a track is a landmark");
  out.write("max_reprojection_error_px", o.max_reprojection_error_px, "px; larger errors are removed after a solve");
  out.write("relinearize_gyro_bias", o.relinearize_gyro_bias, "rad/s");
  out.write("relinearize_accel_bias", o.relinearize_accel_bias, "m/s^2");
  out.write("relinearize_xi", o.relinearize_xi, "max |xi - xi_lin| before an odometry factor is re-preintegrated");
  out.write("prior_fej", o.prior_fej, "keep the prior's linearization points (FEJ)");
  out.write("covariance", o.covariance, "newest keyframe's pose and xi covariance after every solve");
}

}  // namespace skidvio
