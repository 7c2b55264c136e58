#include "filter/zero_velocity_update.h"

namespace skidvio {

UpdateResult zeroVelocityUpdate(State& state, const Vec3& mean_w_m, const ZeroVelocityOptions& options) {
  // r = z - h: [0 - v_G_I; w_m - b_g], H = d h / d [dv; db_g] = I.
  VecX r(6);
  r << -state.imu().v_G_I, mean_w_m - state.imu().b_g;
  const MatX H = MatX::Identity(6, 6);
  const std::vector<StateBlock> blocks = {{StateLayout::kImuOffset + ImuErr::kVel, 3},
                                          {StateLayout::kImuOffset + ImuErr::kBg, 3}};
  MatX R = MatX::Zero(6, 6);
  R.diagonal() << Vec3::Constant(options.sigma_velocity * options.sigma_velocity),
      Vec3::Constant(options.sigma_gyro * options.sigma_gyro);
  return state.update(H, blocks, r, R);
}

}  // namespace skidvio
