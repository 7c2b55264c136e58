#include "core/icr_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace skidvio {

PlanarVelocity icrVelocity(const Xi& xi, double o_l, double o_r, Mat35* d_vel_d_xi, Mat32* d_vel_d_o) {
  const double X_v = xi(XiIndex::X_v);
  const double Y_l = xi(XiIndex::Y_l);
  const double Y_r = xi(XiIndex::Y_r);
  const double alpha_l = xi(XiIndex::alpha_l);
  const double alpha_r = xi(XiIndex::alpha_r);
  const double inv_dY = 1.0 / (Y_l - Y_r);
  // Effective (scaled) track speeds.
  const double s_l = alpha_l * o_l;
  const double s_r = alpha_r * o_r;
  const double diff = s_l - s_r;

  const PlanarVelocity vel((-Y_r * s_l + Y_l * s_r) * inv_dY, X_v * diff * inv_dY, -diff * inv_dY);

  if (d_vel_d_xi) {
    const double inv_dY2 = inv_dY * inv_dY;
    Mat35& J = *d_vel_d_xi;
    // v_x
    J(0, XiIndex::X_v) = 0.0;
    J(0, XiIndex::Y_l) = Y_r * diff * inv_dY2;
    J(0, XiIndex::Y_r) = -Y_l * diff * inv_dY2;
    J(0, XiIndex::alpha_l) = -Y_r * o_l * inv_dY;
    J(0, XiIndex::alpha_r) = Y_l * o_r * inv_dY;
    // v_y
    J(1, XiIndex::X_v) = diff * inv_dY;
    J(1, XiIndex::Y_l) = -X_v * diff * inv_dY2;
    J(1, XiIndex::Y_r) = X_v * diff * inv_dY2;
    J(1, XiIndex::alpha_l) = X_v * o_l * inv_dY;
    J(1, XiIndex::alpha_r) = -X_v * o_r * inv_dY;
    // w_z
    J(2, XiIndex::X_v) = 0.0;
    J(2, XiIndex::Y_l) = diff * inv_dY2;
    J(2, XiIndex::Y_r) = -diff * inv_dY2;
    J(2, XiIndex::alpha_l) = -o_l * inv_dY;
    J(2, XiIndex::alpha_r) = o_r * inv_dY;
  }
  if (d_vel_d_o) {
    Mat32& J = *d_vel_d_o;
    J(0, 0) = -Y_r * alpha_l * inv_dY;
    J(0, 1) = Y_l * alpha_r * inv_dY;
    J(1, 0) = X_v * alpha_l * inv_dY;
    J(1, 1) = -X_v * alpha_r * inv_dY;
    J(2, 0) = -alpha_l * inv_dY;
    J(2, 1) = alpha_r * inv_dY;
  }
  return vel;
}

Xi differentialDriveXi(double track_width_m) {
  Xi xi;
  xi << 0.0, 0.5 * track_width_m, -0.5 * track_width_m, 1.0, 1.0;
  return xi;
}

std::string xiProblem(const Xi& xi) {
  std::ostringstream out;
  if (!xi.allFinite()) {
    out << "kinematic parameters xi are not finite: [" << xi.transpose() << "]";
  } else if (xi(XiIndex::Y_l) - xi(XiIndex::Y_r) < kMinIcrTrackWidth) {
    out << "kinematic parameters: Y_l - Y_r = " << xi(XiIndex::Y_l) - xi(XiIndex::Y_r)
        << " m, expected at least " << kMinIcrTrackWidth
        << " m (Y_l is the left ICR, positive; Y_r the right one, negative)";
  } else if (xi(XiIndex::alpha_l) <= 0.0 || xi(XiIndex::alpha_r) <= 0.0) {
    out << "kinematic parameters: alpha_l = " << xi(XiIndex::alpha_l) << ", alpha_r = " << xi(XiIndex::alpha_r)
        << ", expected both positive";
  }
  return out.str();
}

void validateXi(const Xi& xi) {
  const std::string problem = xiProblem(xi);
  if (!problem.empty()) throw std::invalid_argument(problem);
}

}  // namespace skidvio
