#include "filter/fej_linearization_check.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "filter/msckf_feature_jacobian.h"

namespace skidvio {

double fejProjectionDiscrepancy(const std::vector<CloneObservation>& observations,
                                const std::vector<Pose>& T_G_I_fej, const Pose& T_I_C, const Vec3& p_G_f,
                                int anchor_index) {
  const std::size_t n = observations.size();
  if (T_G_I_fej.size() != n) throw std::invalid_argument("fejProjectionDiscrepancy: sizes differ");
  if (anchor_index < 0 || static_cast<std::size_t>(anchor_index) >= n)
    throw std::invalid_argument("fejProjectionDiscrepancy: anchor out of range");
  const std::size_t a = static_cast<std::size_t>(anchor_index);
  const Pose T_G_A = observations[a].T_G_I * T_I_C;
  const Pose T_G_A_fej = T_G_I_fej[a] * T_I_C;
  const Vec3 p_G_f_fej = T_G_A_fej * (T_G_A.inverse() * p_G_f);
  double worst = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    double z_cur = 0.0, z_fej = 0.0;
    const Vec2 h_cur = projectIntoClone(observations[k].T_G_I, T_I_C, p_G_f, nullptr, nullptr, &z_cur);
    const Vec2 h_fej = projectIntoClone(T_G_I_fej[k], T_I_C, p_G_f_fej, nullptr, nullptr, &z_fej);
    if (!(z_cur > 0.0) || !(z_fej > 0.0)) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, (h_fej - h_cur).norm());
  }
  return worst;
}

}  // namespace skidvio
