#include "tools/run/run_outputs.h"

namespace skidvio {
namespace {
std::filesystem::path created(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  return dir;
}
}  // namespace

RunOutputs::RunOutputs(const std::filesystem::path& dir, bool imu_rate, double imu_rate_hold_s)
    : trajectory_(created(dir) / "trajectory.tum"),
      xi_(dir / "xi.csv", true),
      pose_cov_(dir / "pose_cov.csv"),
      timing_(dir / "timing.csv", kTimingHeader),
      imu_state_(dir / "imu_state.csv",
                 "#timestamp [ns],v_x [m s^-1],v_y [m s^-1],v_z [m s^-1],b_gx [rad s^-1],b_gy [rad s^-1],"
                 "b_gz [rad s^-1],b_ax [m s^-2],b_ay [m s^-2],b_az [m s^-2],t_d [s],t_d_sigma [s]") {
  if (imu_rate) imu_rate_.emplace(dir / "trajectory_imu.tum", imu_rate_hold_s);
}

void RunOutputs::write(const KeyframeEstimate& e) {
  trajectory_.write({e.t_ns, e.T_G_O});
  xi_.write({e.t_ns, e.xi, e.xi_sigma});
  pose_cov_.write({e.t_ns, e.P_O});
  timing_.addInt(e.t_ns)
      .addReal(e.timing.propagation_ms)
      .addReal(e.timing.odometry_ms)
      .addReal(e.timing.msckf_ms)
      .addReal(e.timing.total_ms)
      .addInt(e.num_clones)
      .addInt(e.msckf.used)
      .addInt(static_cast<int>(e.odometry.outcome))
      .addInt(e.xi_degenerate ? 1 : 0);
  timing_.endRow();
  imu_state_.addInt(e.t_ns);
  for (const Vec3* v : {&e.v_G_I, &e.b_g, &e.b_a})
    for (int i = 0; i < 3; ++i) imu_state_.addReal((*v)(i));
  imu_state_.addReal(e.camera_time_offset_s).addReal(e.camera_time_offset_sigma_s);
  imu_state_.endRow();
  last_camera_time_offset_ = {e.camera_time_offset_s, e.camera_time_offset_sigma_s};
  if (imu_rate_) imu_rate_->addKeyframePose({e.t_ns, e.T_G_O});
}

void RunOutputs::writeImuPose(const StampedPose& T_G_O) {
  if (imu_rate_) imu_rate_->addImuPose(T_G_O);
}

void RunOutputs::close() {
  trajectory_.close();
  xi_.close();
  pose_cov_.close();
  timing_.close();
  imu_state_.close();
  if (imu_rate_) imu_rate_->close();
}

}  // namespace skidvio
