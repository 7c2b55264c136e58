#pragma once
/// The camera-IMU time offset t_d in the state (docs/camera_time_offset.md),
/// the OpenVINS way: a camera keyframe is cloned at its key, the frame's
/// stamp + t_d_hat on the IMU clock, and the clone stands for the pose at
/// the true capture time, stamp + t_d. To first order that pose is the
/// clone moved by the pose's rate of change times dt_d = t_d - t_d_hat, so
/// the clone's error is the IMU pose error + J dt_d with J = [w_I; v_G_I]
/// (State::augmentClone). The MSCKF, which sees the capture poses, needs
/// nothing more; updates whose model takes a clone for the pose at its key
/// (wheel odometry, the ground manifold) subtract J dt_d again
/// (addKeyTimeColumn).
#include <vector>

#include "core/sensor_data.h"

#include "filter/state.h"

namespace skidvio {

/// J = d(capture pose)/d(t_d) at the key, in the clone's error [dtheta; dp]
/// (right rotation error, additive position): [w_I; v_G_I], w_I the body
/// rate (gyro minus bias) and v_G_I the velocity at the key.
Vec6 captureTimeJacobian(const Vec3& w_I, const Vec3& v_G_I);

/// The gyro reading to put in J at t_ns: the mean of the samples within
/// window_s / 2 of t_ns, or the reading interpolated at t_ns when window_s
/// is 0 or no sample is that close. One reading is the rate plus the gyro's
/// white noise; where the robot drives straight the true rate is 0 and J's
/// rotation part is that noise alone, so every such keyframe says "t_d = 0"
/// (errors in variables: with a 28x gyro t_d settled at a fifth of the
/// truth, docs/camera_time_offset.md "Rate window"). The window must be
/// centred: a mean of the past lags the rate in turns and biases t_d too;
/// the estimator waits for the samples after the key.
/// Throws std::invalid_argument when `samples` is empty.
Vec3 gyroRateAround(const std::vector<ImuSample>& samples, TimeNs t_ns, double window_s);

/// Whether `samples` (time-ordered) reach the end of gyroRateAround's window
/// at t_ns, i.e. t_ns + window_s / 2: a keyframe whose J takes the window's
/// mean waits until then.
bool rateWindowComplete(const std::vector<ImuSample>& samples, TimeNs t_ns, double window_s);

/// For a measurement h(poses at the clones' keys): with `blocks` naming the
/// columns of H, appends the t_d column -sum_c H_c J_c over the camera
/// clones among the blocks (the pose at a key is the clone minus J dt_d).
/// Nothing happens without the t_d block, or when no block is such a clone.
void addKeyTimeColumn(const State& state, MatX& H, std::vector<StateBlock>& blocks);
/// addKeyTimeColumn in two steps, for a caller that sizes H once (no
/// reallocation): whether the column is needed, then, with H one column
/// wider than `blocks` cover, that last column written and t_d's block added.
bool needsKeyTimeColumn(const State& state, const std::vector<StateBlock>& blocks);
void fillKeyTimeColumn(const State& state, MatX& H, std::vector<StateBlock>& blocks);

}  // namespace skidvio
