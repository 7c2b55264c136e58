#pragma once
/// ICR kinematics of a skid-steering robot (paper eq. ICRmat_5par, DESIGN.md
/// section 3).
///
///   xi = [X_v, Y_l, Y_r, alpha_l, alpha_r],  dY = Y_l - Y_r
///   v_x = (-Y_r alpha_l o_l + Y_l alpha_r o_r) / dY
///   v_y = X_v (alpha_l o_l - alpha_r o_r) / dY
///   w_z = (-alpha_l o_l + alpha_r o_r) / dY
///
/// ICR coordinates are in the odometer frame O (x forward, y left), metres.
#include <string>

#include "core/types.h"

namespace skidvio {

/// Indices into xi, so code never says xi(2).
struct XiIndex {
  static constexpr int X_v = 0;
  static constexpr int Y_l = 1;
  static constexpr int Y_r = 2;
  static constexpr int alpha_l = 3;
  static constexpr int alpha_r = 4;
  static constexpr int kDim = 5;
};

using Xi = Vec5;

/// Body velocity of O in O under the planar assumption: [v_x, v_y, w_z]
/// (m/s, m/s, rad/s); v_z, w_x, w_y are zero (paper selection matrix Pi).
using PlanarVelocity = Vec3;

/// Smallest |Y_l - Y_r| accepted, in metres: below it the model divides by
/// almost zero and the parameters are physically meaningless.
constexpr double kMinIcrTrackWidth = 0.05;

/// Evaluate the ICR model, optionally with its Jacobians w.r.t. xi (3x5) and
/// w.r.t. the wheel speeds [o_l, o_r] (3x2). Does not validate xi: callers
/// on untrusted values use validateXi first.
PlanarVelocity icrVelocity(const Xi& xi, double o_l, double o_r, Mat35* d_vel_d_xi = nullptr,
                           Mat32* d_vel_d_o = nullptr);

/// xi of the ordinary differential-drive model (paper eq. ordinarymodel):
/// [0, b/2, -b/2, 1, 1] for a track width b in metres.
Xi differentialDriveXi(double track_width_m);

/// Empty when xi is usable; otherwise a sentence saying what is wrong
/// (|dY| below kMinIcrTrackWidth, Y_l <= Y_r, alpha not positive, not finite).
std::string xiProblem(const Xi& xi);

/// Throws std::invalid_argument with xiProblem's sentence when xi is unusable.
void validateXi(const Xi& xi);

}  // namespace skidvio
