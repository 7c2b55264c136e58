#include "filter/estimator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/sample_window.h"
#include "filter/camera_time_offset.h"
#include "filter/chi_square.h"
#include "filter/feature_elimination.h"
#include "filter/ground_feature.h"

namespace skidvio {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

PropagatorParams withoutXiWalk(PropagatorParams p) {
  p.sigma_xi_rw.setZero();
  return p;
}

OdometryUpdateOptions odometryForMode(OdometryUpdateOptions o, KinematicsMode mode, bool use_fej) {
  // Releasing xi on a terrain change only makes sense when xi is estimated.
  if (mode != KinematicsMode::kXi) {
    o.release_xi_after_rejections = 0;
    o.xi_step.window_s = 0.0;
  }
  o.use_fej = use_fej;  // linearize as the propagation does
  return o;
}

PropagatorParams forMode(const PropagatorParams& p, KinematicsMode mode) {
  // The ordinary baselines keep xi fixed (or b constant): no random walk.
  return mode == KinematicsMode::kXi ? p : withoutXiWalk(p);
}

// Planar ICR direction of the track width b in xi: xi = [0, b/2, -b/2, 1, 1].
Xi trackWidthDirection() { return (Xi() << 0.0, 0.5, -0.5, 0.0, 0.0).finished(); }

// Variance of a parameter that the mode keeps fixed: tiny but positive, so
// the covariance stays positive definite.
constexpr double kFixedVariance = 1e-14;

}  // namespace

Estimator::Estimator(const EstimatorOptions& options, const Calibration& calibration)
    : options_(options),
      calib_(calibration),
      propagator_(forMode(options.propagation, options.kinematics.mode)),
      propagator_xi_held_(withoutXiWalk(options.propagation)),
      odometry_(odometryForMode(options.odometry, options.kinematics.mode, options.propagation.use_fej), calibration.T_I_O),
      manifold_(options.manifold),
      features_(static_cast<std::size_t>(options.max_clones) + 1),  // a track's longest: the whole window
      xi_observability_(options.kinematics.degeneracy_window_s, options.kinematics.degeneracy_min_excitation,
                        XiObservabilityNoise{options.odometry.noise.speed_density, options.propagation.noise.sigma_gyro}),
      divergence_(options.divergence),
      imu_spacing_(options.sampling.imu_rate_hz),
      wheel_spacing_(options.sampling.wheel_rate_hz) {
  // Events come at rejections and faults, any time in a run: their storage is
  // taken now so that they allocate nothing later (issue 21).
  events_.reserve(kMaxEvents);
  event_text_pool_.resize(kMaxEvents);
  for (std::string& text : event_text_pool_) text.reserve(kEventTextCapacity);
  // The sample buffers hold the still window and the samples ahead of the
  // state (trimBuffers): a few hundred at 200 Hz. Reserved so that a new
  // high (a late keyframe, a faster IMU) does not reallocate them mid-run.
  imu_.reserve(kReservedSamples);
  wheels_.reserve(kReservedSamples);
  if (options_.use_camera) {
    if (!calib_.camera) throw std::invalid_argument("estimator: the camera is enabled but no camera model was given");
    MsckfOptions msckf = options_.msckf;
    msckf.use_fej = options_.propagation.use_fej;  // linearize as the propagation does
    if (msckf.ground.enabled && !groundRowsApply(msckf.ground, calib_.T_I_O, calib_.T_I_C)) {
      msckf.ground.enabled = false;
      std::ostringstream msg;
      msg << "ground rows off: the camera is " << cameraOverGround(calib_.T_I_O, calib_.T_I_C)
          << " m above the odometer frame's ground plane (T_I_O, T_I_C), less than " << kMinCameraOverGroundM
          << " m; check T_I_O";
      event(0, msg.str());
    }
    msckf_ = std::make_unique<MsckfUpdater>(msckf, calib_.T_I_C, calib_.camera->intrinsics().fx, calib_.T_I_O);
  }
  if (options_.max_clones < 2) throw std::invalid_argument("estimator: max_clones must be at least 2");
  // A track spans at most the window and the new clone (feature_elimination.h).
  if (options_.max_clones + 1 > kMaxFeatureObservations)
    throw std::invalid_argument("estimator: max_clones must be at most " + std::to_string(kMaxFeatureObservations - 1));
  // The window holds up to max_clones + 1 clones, and a track as many observations.
  if (msckf_) msckf_->reserve(options_.max_clones + 1, options_.max_clones + 1);
  const XiOptions& k = options_.kinematics;
  validateXi(k.mode == KinematicsMode::kXi ? k.xi_prior : differentialDriveXi(k.track_width_m));
  zupt_gate_nis_ = chiSquareQuantile(6, options_.zupt.gate_probability);
  updateSamplingLimits(0);
}

// --- limits from the data -------------------------------------------------------

void Estimator::updateSamplingLimits(TimeNs t_ns) {
  const SamplingLimitOptions& o = options_.sampling;
  const double dt_imu = imu_spacing_.spacingS(), dt_wheel = wheel_spacing_.spacingS();
  imu_gap_limit_s_ = o.imu_max_gap_s > 0.0 ? o.imu_max_gap_s : o.imu_gap_spacings * dt_imu;
  propagator_.setMaxGapS(imu_gap_limit_s_);
  propagator_xi_held_.setMaxGapS(imu_gap_limit_s_);
  odometry_.setMaxSampleGapS(o.wheel_max_gap_s > 0.0 ? o.wheel_max_gap_s : o.wheel_gap_spacings * dt_wheel);
  still_window_s_ = std::max({options_.still_window_s, o.still_imu_samples * dt_imu, o.still_wheel_samples * dt_wheel});
  init_window_s_ = std::max({options_.init_window_s, o.init_imu_samples * dt_imu, o.init_wheel_samples * dt_wheel});
  still_ = options_.initialization.still;
  if (still_.recent_s > 0.0)
    still_.recent_s = std::max({still_.recent_s, o.recent_imu_samples * dt_imu, o.recent_wheel_samples * dt_wheel});
  reportRateMismatch(t_ns, "imu0", imu_spacing_, imu_rate_reported_);
  reportRateMismatch(t_ns, "wheel0", wheel_spacing_, wheel_rate_reported_);
}

void Estimator::reportRateMismatch(TimeNs t_ns, const char* stream, const SampleSpacing& spacing, bool& reported) {
  if (reported || !spacing.measured() || spacing.rateMismatch() <= options_.sampling.rate_mismatch_warning) return;
  reported = true;
  std::ostringstream msg;
  msg << stream << ": measured rate " << 1.0 / spacing.spacingS() << " Hz, the config says "
      << spacing.configuredRateHz() << " Hz: the limits follow the measured rate (set rate_hz to silence this)";
  event(t_ns, msg.str());
}

// --- input --------------------------------------------------------------------

void Estimator::addImu(const ImuSample& s) {
  ++counters_.imu_samples;
  if (!s.w_m.allFinite() || !s.a_m.allFinite() || (!imu_.empty() && s.t_ns <= imu_.back().t_ns)) {
    ++counters_.imu_dropped;
    event(s.t_ns, "IMU sample dropped (non-finite or not after the previous one)");
    return;
  }
  const SampleRangeOptions& range = options_.sample_range;
  if (s.w_m.cwiseAbs().maxCoeff() > range.max_gyro_rad_s || s.a_m.cwiseAbs().maxCoeff() > range.max_accel_m_s2) {
    ++counters_.imu_out_of_range;
    std::ostringstream msg;
    msg << "IMU sample dropped: beyond the physical range (gyro " << s.w_m.transpose() << " rad/s, accel "
        << s.a_m.transpose() << " m/s^2)";
    event(s.t_ns, msg.str());
    return;
  }
  repairGyroSpike(s);
  imu_.push_back(s);
  if (imu_spacing_.add(s.t_ns)) updateSamplingLimits(s.t_ns);
  if (!initialized()) {
    tryInitialize();
    return;
  }
  processPending();
}

void Estimator::repairGyroSpike(const ImuSample& next) {
  // The newest buffered sample b between its neighbours a and next: a
  // spike when b is far from both while they agree. Only while b is still
  // ahead of the state (not yet integrated); a keyframe that already used it
  // keeps it.
  const double limit = options_.sample_range.max_gyro_spike_rad_s;
  if (limit <= 0.0 || imu_.size() < 2) return;
  ImuSample& b = imu_[imu_.size() - 1];
  const ImuSample& a = imu_[imu_.size() - 2];
  if (state_ && b.t_ns <= state_->timeNs()) return;
  const Vec3 from_a = (b.w_m - a.w_m).cwiseAbs(), from_next = (b.w_m - next.w_m).cwiseAbs();
  const Vec3 between = (next.w_m - a.w_m).cwiseAbs();
  bool spike = false;
  for (int i = 0; i < 3; ++i) spike |= from_a[i] > limit && from_next[i] > limit && between[i] < 0.5 * limit;
  if (!spike) return;
  const double u = static_cast<double>(b.t_ns - a.t_ns) / static_cast<double>(next.t_ns - a.t_ns);
  std::ostringstream msg;
  msg << "gyro spike interpolated away (" << b.w_m.transpose() << " rad/s between " << a.w_m.transpose() << " and "
      << next.w_m.transpose() << ")";
  b.w_m = a.w_m + u * (next.w_m - a.w_m);
  ++counters_.gyro_spikes;
  event(b.t_ns, msg.str());
}

void Estimator::addWheel(const WheelSample& s) {
  ++counters_.wheel_samples;
  if (!std::isfinite(s.v_left) || !std::isfinite(s.v_right) || (!wheels_.empty() && s.t_ns <= wheels_.back().t_ns)) {
    ++counters_.wheel_dropped;
    event(s.t_ns, "wheel sample dropped (non-finite or not after the previous one)");
    return;
  }
  if (std::max(std::abs(s.v_left), std::abs(s.v_right)) > options_.sample_range.max_wheel_speed_m_s) {
    ++counters_.wheel_out_of_range;
    std::ostringstream msg;
    msg << "wheel sample dropped: beyond the physical range (" << s.v_left << ", " << s.v_right << " m/s)";
    event(s.t_ns, msg.str());
    return;
  }
  wheels_.push_back(s);
  if (wheel_spacing_.add(s.t_ns)) updateSamplingLimits(s.t_ns);
  wheel_noise_.add(s);
  if (!initialized()) return;

  // Observability of xi from the motion: wheel speeds and the gyro's yaw rate of O.
  if (!imu_.empty()) {
    const Vec3 w_O = calib_.T_I_O.R.transpose() * (imu_.back().w_m - state_->imu().b_g);
    xi_observability_.add(s.t_ns, state_->xi(), s.v_left, s.v_right, w_O.z());
  }

  const bool camera_expected = options_.use_camera;
  const bool camera_live =
      camera_expected && last_frame_ns_ >= 0 && toSeconds(s.t_ns - last_frame_ns_) <= options_.camera_timeout_s;
  if (camera_expected && !camera_live && !camera_silent_ && last_frame_ns_ >= 0) {
    camera_silent_ = true;
    ++counters_.camera_blackouts;
    event(s.t_ns, "camera silent: continuing wheel-inertial");
  }
  if (camera_live || pending_) return;
  // Wheel-inertial mode: the wheels' clock drives keyframes and still updates.
  const bool still = isStill(s.t_ns);  // once: both decisions below need it
  const KeyframeReason reason = decide(s.t_ns, still);
  if (reason != KeyframeReason::kNone) {
    pending_ = PendingKeyframe{s.t_ns, std::nullopt, reason, false};
  } else if (options_.use_zupt && toSeconds(s.t_ns - last_still_update_ns_) >= options_.zupt_interval_s && still) {
    pending_ = PendingKeyframe{s.t_ns, std::nullopt, KeyframeReason::kNone, true};
  }
  processPending();
}

void Estimator::addFrame(const FeatureFrame& frame) {
  ++counters_.frames;
  if (last_frame_ns_ >= 0 && frame.t_ns <= last_frame_ns_) {
    ++counters_.frames_dropped;
    event(frame.t_ns, "camera frame dropped (not after the previous one)");
    return;
  }
  if (camera_silent_) event(frame.t_ns, "camera back");
  camera_silent_ = false;
  last_frame_ns_ = frame.t_ns;
  if (!options_.use_camera || !initialized()) return;
  // Decisions compare keys with keys: last_keyframe_ns_ is a key, and with
  // t_d estimated a frame's key is not its stamp (captureKey).
  if (pending_ && imuSilentAt(frame.t_ns) &&
      toSeconds(captureKey(frame.t_ns) - last_keyframe_ns_) <= options_.keyframes.max_interval_s) {
    // An IMU gap (docs/filter_state.md "IMU gaps"): no keyframe from held
    // readings. The newest keyframe waits for the samples after the gap, as
    // long as the keyframe interval allows.
    deferForImuGap(frame);
    return;
  }
  if (pending_) processPendingNow();  // the IMU is a little behind the previous request: do it with what there is
  const bool still = isStill(frame.t_ns);  // once: both decisions below need it
  const TimeNs key = captureKey(frame.t_ns);
  const KeyframeReason reason = decide(key, still);
  if (reason != KeyframeReason::kNone) {
    pending_ = makePending(key, &frame, reason, false);
    if (!still && frozenLike(frame)) pending_->frame->features.clear();  // a keyframe from the motion sensors only
    last_keyframe_features_.assign(frame.features.begin(), frame.features.end());
  } else {
    ++counters_.frames_skipped;
    if (options_.use_zupt && toSeconds(frame.t_ns - last_still_update_ns_) >= options_.zupt_interval_s && still)
      pending_ = makePending(frame.t_ns, nullptr, KeyframeReason::kNone, true);
  }
  processPending();
}

bool Estimator::frozenLike(const FeatureFrame& frame) {
  // Real images, even of a still scene, never give the same subpixel tracks
  // twice; a driver that repeats its last image does. While the robot moves
  // they would tell the filter it stands still.
  const bool same = !frame.features.empty() && frame.features.size() == last_keyframe_features_.size() &&
                    std::equal(frame.features.begin(), frame.features.end(), last_keyframe_features_.begin(),
                               [](const FeatureObservation& a, const FeatureObservation& b) {
                                 return a.feature_id == b.feature_id && a.uv == b.uv;
                               });
  if (same) {
    ++counters_.frozen_frames;
    if (!camera_frozen_) event(frame.t_ns, "camera frozen: a frame identical to the last keyframe's while moving; "
                                           "keyframes without features until it changes");
  } else if (camera_frozen_) {
    event(frame.t_ns, "camera unfrozen");
  }
  camera_frozen_ = same;
  return same;
}

bool Estimator::imuSilentAt(TimeNs t_ns) const {
  return !imu_.empty() && toSeconds(t_ns - imu_.back().t_ns) > imu_gap_limit_s_;
}

void Estimator::deferForImuGap(const FeatureFrame& frame) {
  const TimeNs gap_begin_ns = imu_.back().t_ns;
  if (gap_begin_ns != imu_gap_seen_ns_) {
    imu_gap_seen_ns_ = gap_begin_ns;
    ++counters_.imu_gaps;
    std::ostringstream msg;
    msg << "IMU silent since " << toSeconds(gap_begin_ns) << " s: keyframes wait for the IMU";
    event(frame.t_ns, msg.str());
  }
  ++counters_.frames_skipped;
  const TimeNs key = captureKey(frame.t_ns);
  const KeyframeReason reason = decide(key, isStill(frame.t_ns));
  if (reason == KeyframeReason::kNone) return;
  ++counters_.keyframes_deferred;  // the request it replaces is dropped
  pending_ = PendingKeyframe{key, frame, reason, false};
}

TimeNs Estimator::captureKey(TimeNs frame_t_ns) const {
  if (!state_->hasCameraTimeOffset()) return frame_t_ns;
  const double max_s = options_.camera_time_offset.max_abs_s;
  // A key at or before the state's time (t_d < 0 right after a keyframe or a
  // still update) is skipped as any such request is (processKeyframe).
  return frame_t_ns + fromSeconds(std::clamp(state_->cameraTimeOffset(), -max_s, max_s));
}

Vec6 Estimator::captureJacobianNow() const {
  const ImuState& x = state_->imu();
  return captureTimeJacobian(gyroRateAround(imu_, state_->timeNs(), options_.camera_time_offset.rate_window_s) - x.b_g,
                             x.v_G_I);
}

void Estimator::checkCameraTimeOffset(TimeNs t_ns) {
  if (!state_->hasCameraTimeOffset()) return;
  const double t_d = state_->cameraTimeOffset();
  if (std::abs(t_d) <= options_.camera_time_offset.max_abs_s) return;
  // Past the bound the keys no longer follow it (captureKey clamps): a clock
  // jump or a run away; start the estimate afresh rather than trust it.
  VecX dx = VecX::Zero(state_->dim());
  dx(state_->cameraTimeOffsetBlock().offset) = -t_d;
  state_->boxplusInPlace(dx);
  const double sigma = options_.camera_time_offset.sigma_s;
  state_->addProcessNoise(state_->cameraTimeOffsetBlock(), VecX::Constant(1, sigma * sigma));
  ++counters_.camera_time_offset_resets;
  std::ostringstream msg;
  msg << "camera time offset estimate " << t_d << " s beyond filter.camera_time_offset.max_abs_s: reset to 0";
  event(t_ns, msg.str());
}

bool Estimator::wantsFrame(TimeNs t_ns) const {
  return options_.use_camera && initialized() && decide(captureKey(t_ns), isStill(t_ns)) != KeyframeReason::kNone;
}

void Estimator::finish() {
  if (!pending_ || !initialized()) return;
  const PendingKeyframe p = *pending_;
  pending_.reset();
  p.zupt ? processStill(p.t_ns) : processKeyframe(p);
}

std::optional<StampedPose> Estimator::predictedPoseAtLatestImu() {
  if (!initialized() || imu_.empty()) return std::nullopt;
  const ImuState& x = imu_rate_.predict(state_->imu(), state_->timeNs(), imu_, propagator_);
  return StampedPose{imu_rate_.timeNs(), odometerPose(x)};
}

std::optional<ImuRatePrediction> Estimator::predictedAtLatestImu() {
  if (!initialized() || imu_.empty()) return std::nullopt;
  ImuRatePrediction p;
  p.x = imu_rate_.predict(state_->imu(), state_->timeNs(), imu_, propagator_);
  p.t_ns = imu_rate_.timeNs();
  p.T_G_O = odometerPose(p.x);
  p.P_imu = imu_rate_.covariance(state_->covarianceOf({State::imuBlock()}), imu_, propagator_);
  p.P_O = odometerPoseCovariance(p.x, p.P_imu.topLeftCorner<ImuErr::kPoseDim, ImuErr::kPoseDim>());
  return p;
}

Mat6 Estimator::odometerPoseCovariance(const ImuState& x, const Mat6& P_pose_I) const {
  // [dtheta_O; dp_G_O] = J [dtheta_I; dp_G_I]: dtheta_O = R_O_I dtheta_I,
  // dp_G_O = dp_G_I - R_G_I [p_I_O]x dtheta_I.
  Mat6 J = Mat6::Zero();
  J.block<3, 3>(kPoseRotOffset, kPoseRotOffset) = calib_.T_I_O.R.transpose();
  J.block<3, 3>(kPosePosOffset, kPoseRotOffset) = -x.R_G_I * skew(calib_.T_I_O.p);
  J.block<3, 3>(kPosePosOffset, kPosePosOffset) = Mat3::Identity();
  return J * P_pose_I * J.transpose();
}

std::vector<KeyframeEstimate> Estimator::takeEstimates() {
  std::vector<KeyframeEstimate> out;
  out.swap(estimates_);
  return out;
}

void Estimator::takeEstimates(std::vector<KeyframeEstimate>& out) {
  out.clear();
  out.swap(estimates_);
}

// --- initialization -----------------------------------------------------------

void Estimator::tryInitialize() {
  const XiOptions& k = options_.kinematics;
  const Xi xi = k.mode == KinematicsMode::kXi ? k.xi_prior : differentialDriveXi(k.track_width_m);
  InitializerOptions init_options = options_.initialization;
  init_options.still = still_;  // with the trailing part sized for the measured rates
  const std::optional<InitialState> recent =
      initializeFromRecent(imu_, wheels_, init_window_s_, calib_.T_I_O, xi, init_options);
  if (!recent) return;  // not enough data yet
  const InitialState& init = *recent;
  // No gravity in the accelerometer (a dead sensor, readings in g): no
  // attitude can come from it, so no start; said once, retried on later windows.
  const double mean_norm = init.stats.mean_a_m.norm();
  const double gravity = options_.initialization.gravity;
  if (std::abs(mean_norm / gravity - 1.0) > InitializerOptions::kMaxGravityMismatch) {
    if (!gravity_refusal_reported_) {
      std::ostringstream msg;
      msg << "not initialized: the accelerometer's mean over the start window is " << mean_norm
          << " m/s^2, not gravity (" << gravity << "): a dead accelerometer or readings not in m/s^2";
      event(init.t_ns, msg.str());
      gravity_refusal_reported_ = true;
    }
    return;
  }
  const std::size_t imu_used = init.stats.imu_samples;
  initial_ = makeStateInit(init);
  state_ = std::make_unique<State>(initial_);
  last_keyframe_ns_ = init.t_ns;
  last_still_update_ns_ = init.t_ns;
  std::ostringstream msg;
  msg << "initialized " << (init.from_motion ? "in motion" : "at rest") << " from " << imu_used << " IMU samples";
  event(init.t_ns, msg.str());
  trimBuffers();
}

StateInit Estimator::makeStateInit(const InitialState& init) {
  StateInit s;
  s.t_ns = init.t_ns;
  s.imu = init.imu;
  s.P_imu = init.P;
  const XiOptions& k = options_.kinematics;
  switch (k.mode) {
    case KinematicsMode::kXi:
      s.xi = k.xi_prior;
      s.P_xi = k.xi_prior_sigma.array().square().matrix().asDiagonal();
      break;
    case KinematicsMode::kOrdinary:
      s.xi = differentialDriveXi(k.track_width_m);
      s.P_xi = Mat5::Identity() * kFixedVariance;
      break;
    case KinematicsMode::kOrdinaryB: {
      s.xi = differentialDriveXi(k.track_width_m);
      const Xi J = trackWidthDirection();
      s.P_xi = J * J.transpose() * (k.track_width_sigma_m * k.track_width_sigma_m) +
               Mat5::Identity() * kFixedVariance;
      break;
    }
  }
  s.use_camera_time_offset = options_.use_camera && options_.camera_time_offset.estimate;
  s.P_camera_time_offset = options_.camera_time_offset.sigma_s * options_.camera_time_offset.sigma_s;
  const GroundFeatureOptions& ground = options_.msckf.ground;
  s.use_ground_offset = options_.use_camera && ground.estimate_offset &&
                        groundRowsApply(ground, calib_.T_I_O, calib_.T_I_C);
  s.P_ground_offset = ground.offset_sigma_m * ground.offset_sigma_m;
  // The window holds max_clones + 1 clones between augmentation and
  // marginalization: its covariance storage once, not per keyframe.
  s.reserve_clones = options_.max_clones + 1;
  s.use_manifold = options_.manifold.enabled;
  if (s.use_manifold) {
    // m is expressed about an anchor at the robot's odometer origin (docs/ground_manifold.md).
    const ManifoldPrior prior = manifold_.initialize(init.imu.pose() * calib_.T_I_O);
    s.m = prior.m;
    s.P_m = prior.P_m;
  }
  return s;
}

// --- decisions ----------------------------------------------------------------

MotionSinceKeyframe Estimator::motionSinceKeyframe(TimeNs t_ns, bool still) const {
  MotionSinceKeyframe m;
  m.elapsed_s = toSeconds(t_ns - last_keyframe_ns_);
  m.still = still;
  if (!wheels_.empty() && t_ns > last_keyframe_ns_) {
    const TimeNs t_end = std::min(t_ns, wheels_.back().t_ns);
    if (t_end > last_keyframe_ns_) {
      const OdometryIncrement inc =
          preintegrateWheels(wheels_, last_keyframe_ns_, t_end, state_->xi(), options_.odometry.noise);
      m.distance_m = inc.distance_m;
      m.yaw_rad = inc.yaw_rad;
    }
  }
  return m;
}

bool Estimator::isStill(TimeNs t_ns) const {
  const TimeNs t0 = t_ns - fromSeconds(still_window_s_);
  if (imu_.empty() || wheels_.empty() || imu_.front().t_ns > t0 || wheels_.front().t_ns > t0) return false;
  stillWindow(t_ns);
  return detectStill(still_imu_, still_wheels_, still_).still;
}

void Estimator::stillWindow(TimeNs t_ns) const {
  const TimeNs t0 = t_ns - fromSeconds(still_window_s_);
  samplesBetween(imu_, t0, t_ns, still_imu_);
  samplesBetween(wheels_, t0, t_ns, still_wheels_);
}

KeyframeReason Estimator::decide(TimeNs t_ns, bool still) const {
  if (!initialized() || t_ns <= state_->timeNs()) return KeyframeReason::kNone;
  if (state_->clones().empty()) return KeyframeReason::kMaxInterval;  // the first keyframe
  const MotionSinceKeyframe motion = motionSinceKeyframe(t_ns, still);
  const KeyframeReason reason = keyframeDecision(motion, options_.keyframes);
  if (reason == KeyframeReason::kNone && motion.still && motion.elapsed_s >= options_.max_still_interval_s)
    return KeyframeReason::kMaxInterval;
  return reason;
}

// --- processing ---------------------------------------------------------------

void Estimator::processPending() {
  // The propagation to the key reads the samples up to the first at or after
  // it; that one is integrated only once its successor is in, so that
  // repairGyroSpike has checked it. (A key between two samples, as camera
  // stamps on real data or a key moved by t_d are, would otherwise integrate
  // the newest, unchecked sample.)
  if (!pending_) return;
  const auto first_at_or_after = std::lower_bound(
      imu_.begin(), imu_.end(), pending_->t_ns, [](const ImuSample& s, TimeNs t) { return s.t_ns < t; });
  if (first_at_or_after == imu_.end() || std::next(first_at_or_after) == imu_.end()) return;
  // A camera keyframe with t_d in the state also waits for the second half
  // of the capture Jacobian's rate window (captureJacobianNow): a window of
  // the past alone lags the rate and biases t_d.
  if (pending_->frame && state_ && state_->hasCameraTimeOffset() &&
      !rateWindowComplete(imu_, pending_->t_ns, options_.camera_time_offset.rate_window_s))
    return;
  processPendingNow();
}

Estimator::PendingKeyframe Estimator::makePending(TimeNs t_ns, const FeatureFrame* frame, KeyframeReason reason,
                                                  bool zupt) {
  PendingKeyframe p{t_ns, std::nullopt, reason, zupt};
  if (frame != nullptr) {
    spare_features_.assign(frame->features.begin(), frame->features.end());
    p.frame = FeatureFrame{frame->t_ns, std::move(spare_features_)};
    spare_features_.clear();
  }
  return p;
}

void Estimator::processPendingNow() {
  PendingKeyframe p = std::move(*pending_);
  pending_.reset();
  p.zupt ? processStill(p.t_ns) : processKeyframe(p);
  if (p.frame && p.frame->features.capacity() > spare_features_.capacity())
    spare_features_.swap(p.frame->features);  // the next pending keyframe's storage
}

void Estimator::propagateTo(TimeNs t_ns) {
  if (t_ns <= state_->timeNs()) return;
  const bool hold = options_.kinematics.hold_xi_when_degenerate && xi_degenerate_;
  const PropagationReport report = (hold ? propagator_xi_held_ : propagator_).propagate(*state_, imu_, t_ns);
  // A gap (docs/filter_state.md "IMU gaps") is propagated through with the
  // gap process noise; it is counted once, reported when first seen while
  // the IMU is still silent and again when the samples after it arrive.
  if (report.max_gap_s <= imu_gap_limit_s_) return;
  imu_gap_since_clone_ = true;
  if (report.gap_begin_ns != imu_gap_seen_ns_) {
    imu_gap_seen_ns_ = report.gap_begin_ns;
    ++counters_.imu_gaps;
    if (!report.gap_closed) event(t_ns, "IMU silent: propagating on the last sample with inflated process noise");
  }
  if (report.gap_closed && report.gap_begin_ns != imu_gap_closed_ns_) {
    imu_gap_closed_ns_ = report.gap_begin_ns;
    std::ostringstream msg;
    msg << "IMU gap of " << report.max_gap_s << " s bridged with inflated process noise";
    event(t_ns, msg.str());
  }
}

void Estimator::processStill(TimeNs t_ns) {
  if (t_ns <= state_->timeNs()) return;
  propagateTo(t_ns);
  stillWindow(t_ns);
  const StillStats still = detectStill(still_imu_, still_wheels_, still_);
  recoverStillDivergence(t_ns, still.mean_w_m);
  const UpdateResult zupt = zeroVelocityUpdate(*state_, still.mean_w_m, options_.zupt);
  if (!zupt.ok()) {
    ++counters_.update_failures;
    event(t_ns, "zero-velocity update failed: " + zupt.describe());
  }
  ++counters_.zero_velocity_updates;
  last_still_update_ns_ = t_ns;
  checkHealthAndRecover(t_ns);
  trimBuffers();
}

void Estimator::processKeyframe(const PendingKeyframe& p) {
  if (p.t_ns <= state_->timeNs()) return;
  const Clock::time_point t_start = Clock::now();
  KeyframeTiming timing;
  propagateTo(p.t_ns);
  timing.propagation_ms = msSince(t_start);

  const TimeNs previous = state_->clones().empty() ? -1 : state_->clones().rbegin()->first;
  // A camera clone stands for the pose at the capture time (camera_time_offset.h).
  const TimeNs t = state_->augmentClone(p.frame && state_->hasCameraTimeOffset() ? captureJacobianNow() : Vec6::Zero());
  // Across an IMU gap the terrain constraints are the only tilt information:
  // weaker odometry roll/pitch, no manifold (ImuGapConstraintOptions).
  const bool over_imu_gap = imu_gap_since_clone_;
  imu_gap_since_clone_ = false;

  Clock::time_point t_stage = Clock::now();
  OdometryUpdateStats odo;
  if (options_.use_wheels && previous >= 0) {
    if (const std::optional<double> density = wheel_noise_.density()) odometry_.setMeasuredSpeedDensity(*density);
    odo = odometry_.update(*state_, wheels_, previous, t,
                           over_imu_gap ? options_.imu_gap.odometry_roll_pitch_per_sqrt_m : 0.0);
    switch (odo.outcome) {
      case OdometryUpdateOutcome::kApplied: ++counters_.odometry_applied; break;
      case OdometryUpdateOutcome::kAppliedAfterXiRelease:
        ++counters_.odometry_applied;
        ++counters_.xi_releases;
        event(t, "wheels disagree persistently (terrain change?): xi released");
        break;
      case OdometryUpdateOutcome::kGatedOut:
        ++counters_.odometry_gated_out;
        event(t, "odometry constraint rejected by the chi-square gate (slip?)");
        break;
      case OdometryUpdateOutcome::kSampleGap:
        ++counters_.odometry_gaps;
        event(t, "odometry constraint skipped: wheel-sample gap");
        break;
      case OdometryUpdateOutcome::kUpdateFailed:
        ++counters_.update_failures;
        event(t, "odometry update failed: " + odo.state_update.describe());
        break;
      case OdometryUpdateOutcome::kNoSamples: break;
    }
    if (odo.xi_step) {
      ++counters_.xi_releases;
      std::ostringstream msg;
      msg << "wheels biased along xi over the step window (terrain change): xi released (T "
          << odo.xi_step_decision.statistic << ", min z " << odo.xi_step_decision.min_block_z << ", shift "
          << odo.xi_step_decision.xi_shift.transpose() << ")";
      event(t, msg.str());
    }
  }
  timing.odometry_ms = msSince(t_stage);

  t_stage = Clock::now();
  ManifoldUpdateStats manifold;
  if (state_->hasManifold() && (!over_imu_gap || options_.imu_gap.manifold)) {
    manifold = manifold_.update(*state_, t, calib_.T_I_O);
    if (manifold.outcome == ManifoldUpdateOutcome::kApplied) ++counters_.manifold_applied;
    if (manifold.outcome == ManifoldUpdateOutcome::kGatedOut) ++counters_.manifold_gated_out;
    if (manifold.outcome == ManifoldUpdateOutcome::kUpdateFailed) {
      ++counters_.update_failures;
      event(t, "manifold update failed: " + manifold.state_update.describe());
    }
    if (manifold_.maybeReanchor(*state_, (state_->clone(t).T_G_I * calib_.T_I_O).p)) ++counters_.manifold_reanchors;
  }
  timing.manifold_ms = msSince(t_stage);

  t_stage = Clock::now();
  MsckfStats msckf;
  if (p.frame) {
    for (const FeatureObservation& f : p.frame->features) {
      const std::optional<Vec2> xy = calib_.camera->undistort(f.uv);
      if (!xy) {
        ++counters_.undistort_failed;
        continue;
      }
      features_.add(f.feature_id, t, *xy);
    }
  }
  std::vector<const FeatureTrack*>& tracks = msckf_tracks_;
  tracks.clear();
  features_.takeLost(t, &tracks);
  const bool window_full = static_cast<int>(state_->clones().size()) > options_.max_clones;
  const TimeNs oldest = state_->clones().begin()->first;
  if (window_full) features_.takeObservedAt(oldest, &tracks);
  if (state_->hasGroundOffset() && t > last_keyframe_ns_) {
    // z_O_ground's random walk since the last keyframe (the ground changes: grass, load).
    const double walk = options_.msckf.ground.offset_walk_m_per_sqrt_s;
    state_->addProcessNoise(state_->groundOffsetBlock(), VecX::Constant(1, walk * walk * toSeconds(t - last_keyframe_ns_)));
  }
  if (msckf_ && !tracks.empty()) {
    msckf = msckf_->update(*state_, tracks);
    counters_.msckf_features_used += msckf.used;
    counters_.msckf_gated_out += msckf.gated_out;
    counters_.msckf_ground_rows += msckf.ground_rows;
    counters_.msckf_ground_rejected += msckf.ground_rejected;
    counters_.msckf_low_parallax += msckf.low_parallax;
    counters_.msckf_triangulation_failed += msckf.triangulation_failed;
    if (!msckf.update_ok) {
      ++counters_.update_failures;
      event(t, "MSCKF update failed: " + msckf.state_update.describe());
    }
  }
  tracks.clear();
  features_.recycleTaken();
  if (window_full) {
    state_->marginalizeClone(oldest);
    features_.removeCloneTime(oldest);
  }
  timing.msckf_ms = msSince(t_stage);

  const XiObservability obs = xi_observability_.evaluate();
  xi_degenerate_ = obs.degenerate;
  xi_observability_value_ = obs.excitation;
  checkHealthAndRecover(t);
  checkCameraTimeOffset(t);
  checkDivergence(t, odo);

  last_keyframe_ns_ = t;
  ++counters_.keyframes;
  if (!p.frame) ++counters_.wheel_keyframes;
  timing.total_ms = msSince(t_start);
  KeyframeEstimate e = makeEstimate(p);
  e.msckf = msckf;
  e.odometry = odo;
  e.manifold = manifold;
  e.timing = timing;
  estimates_.push_back(e);
  trimBuffers();
}

KeyframeEstimate Estimator::makeEstimate(const PendingKeyframe& p) const {
  KeyframeEstimate e;
  const ImuState& x = state_->imu();
  e.t_ns = state_->timeNs();
  e.T_G_O = odometerPose(x);
  // Blocks read in place (covarianceOf would build a matrix and a block list).
  const auto P = state_->covariance();
  e.P_O = odometerPoseCovariance(
      x, P.block<ImuErr::kPoseDim, ImuErr::kPoseDim>(State::imuPoseBlock().offset, State::imuPoseBlock().offset));
  e.v_G_I = x.v_G_I;
  e.b_g = x.b_g;
  e.b_a = x.b_a;
  e.xi = state_->xi();
  e.xi_sigma = P.block<StateLayout::kXiDim, StateLayout::kXiDim>(State::xiBlock().offset, State::xiBlock().offset)
                   .diagonal()
                   .cwiseMax(0.0)
                   .cwiseSqrt();
  e.xi_degenerate = xi_degenerate_;
  e.xi_observability = xi_observability_value_;
  e.reason = p.reason;
  e.from_camera = p.frame.has_value();
  e.num_clones = static_cast<int>(state_->clones().size());
  if (state_->hasCameraTimeOffset()) {
    e.camera_time_offset_s = state_->cameraTimeOffset();
    e.camera_time_offset_sigma_s =
        std::sqrt(std::max(0.0, P(state_->cameraTimeOffsetBlock().offset, state_->cameraTimeOffsetBlock().offset)));
  }
  return e;
}

void Estimator::checkHealthAndRecover(TimeNs t_ns) {
  const CovarianceHealth health = state_->checkHealth();
  const bool mean_ok = state_->imu().v_G_I.allFinite() && state_->imu().p_G_I.allFinite() && state_->xi().allFinite();
  if (health.ok() && mean_ok) return;
  // Recover: restart the filter around the current mean (or the initial one
  // if the mean itself is broken), with the initial uncertainty.
  ++counters_.covariance_resets;
  event(t_ns, "filter reset: " + (health.ok() ? std::string("non-finite mean") : health.describe()));
  StateInit s = initial_;
  s.t_ns = state_->timeNs();
  if (mean_ok) {
    s.imu = state_->imu();
    s.xi = state_->xi();
    if (std::isfinite(state_->cameraTimeOffset())) s.camera_time_offset_s = state_->cameraTimeOffset();
    if (std::isfinite(state_->groundOffset())) s.ground_offset_m = state_->groundOffset();
  }
  if (s.use_manifold) {
    // The old m belongs to the old anchor: start the surface afresh here.
    const ManifoldPrior prior = manifold_.initialize(s.imu.pose() * calib_.T_I_O);
    s.m = prior.m;
    s.P_m = prior.P_m;
  }
  state_ = std::make_unique<State>(s);
  features_.clear();
  last_keyframe_ns_ = s.t_ns;
}

std::optional<PlanarVelocity> Estimator::wheelVelocity(TimeNs t_ns, double window_s) const {
  // No copy of the window: this runs at every keyframe.
  const TimeNs t0 = t_ns - fromSeconds(window_s);
  auto it = std::lower_bound(wheels_.begin(), wheels_.end(), t0,
                             [](const WheelSample& s, TimeNs t) { return s.t_ns < t; });
  double v_l = 0.0, v_r = 0.0;
  int n = 0;
  for (; it != wheels_.end() && it->t_ns <= t_ns; ++it, ++n) {
    v_l += it->v_left;
    v_r += it->v_right;
  }
  if (n == 0) return std::nullopt;
  return icrVelocity(state_->xi(), v_l / n, v_r / n);
}

void Estimator::checkDivergence(TimeNs t_ns, const OdometryUpdateStats& odometry) {
  // An xi outside the ICR model's valid region (Y_l <= Y_r, an alpha <= 0)
  // turns every wheel reading into nonsense, and a recovery through it would
  // take its velocity from that nonsense (a drawn robot reached 329 m/s):
  // back to the prior, with the prior's uncertainty added.
  const std::string xi_problem = xiProblem(state_->xi());
  if (!xi_problem.empty() && options_.kinematics.mode == KinematicsMode::kXi) {
    VecX dx = VecX::Zero(state_->dim());
    dx.segment<StateLayout::kXiDim>(StateLayout::kXiOffset) = options_.kinematics.xi_prior - state_->xi();
    state_->boxplusInPlace(dx);
    state_->addProcessNoise(State::xiBlock(), options_.kinematics.xi_prior_sigma.array().square().matrix());
    ++counters_.xi_resets;
    event(t_ns, "xi left its valid region (" + xi_problem + "): reset to the prior");
  }
  const ImuState& x = state_->imu();
  const Mat3 R_G_O = x.R_G_I * calib_.T_I_O.R;
  // Velocity of O: v_G_O = v_G_I + R_G_I (w_I x p_I_O), w_I from the latest gyro sample.
  const Vec3 w_I = imu_.empty() ? Vec3::Zero() : Vec3(imu_.back().w_m - x.b_g);
  DivergenceInput in;
  in.v_filter_O = R_G_O.transpose() * (x.v_G_I + x.R_G_I * w_I.cross(calib_.T_I_O.p));
  // Over a few wheel samples: one sample of encoder noise is not a velocity.
  const double window_s = std::max(0.3, 3.0 * wheel_spacing_.spacingS());
  const std::optional<PlanarVelocity> wheels =
      options_.use_wheels ? wheelVelocity(t_ns, window_s) : std::optional<PlanarVelocity>();
  in.speed_limit_m_s = options_.sample_range.max_wheel_speed_m_s;
  if (wheels) {
    in.wheels_valid = true;
    in.v_wheels_O = Vec3((*wheels)(0), (*wheels)(1), 0.0);
  }
  const Vec3 p_G_O = (x.pose() * calib_.T_I_O).p;
  if (last_estimate_p_G_O_ && odometry.outcome != OdometryUpdateOutcome::kNoSamples) {
    in.estimate_step_m = (p_G_O - *last_estimate_p_G_O_).head<2>().norm();
    in.wheel_distance_m = odometry.distance_m;
  }
  last_estimate_p_G_O_ = p_G_O;
  in.odometry_rejected = odometry.outcome == OdometryUpdateOutcome::kGatedOut;
  in.odometry_used = odometry.outcome == OdometryUpdateOutcome::kApplied ||
                     odometry.outcome == OdometryUpdateOutcome::kAppliedAfterXiRelease;
  const std::string why = divergence_.observe(in);
  if (divergence_.jumped()) {
    ++counters_.estimate_jumps;
    std::ostringstream msg;
    msg << "estimate jumped " << in.estimate_step_m << " m between keyframes while the wheels drove "
        << in.wheel_distance_m << " m";
    event(t_ns, msg.str());
  }
  if (divergence_.rejectionStreakReached()) {
    ++counters_.rejection_streaks;
    std::ostringstream msg;
    msg << "wheels rejected " << options_.divergence.rejection_streak
        << " intervals in a row (a model that does not fit, or a diverging state)";
    event(t_ns, msg.str());
  }
  if (why.empty()) return;
  if (!options_.divergence.enabled) {
    event(t_ns, "divergence: " + why + " (recovery disabled: filter.health.divergence_recovery)");
    return;
  }

  // Repair: the velocity the wheels give (without them, none: zero, with a
  // third of the top speed as its sigma), and the uncertainty of a start in
  // motion on everything that could have carried the filter away.
  const InitializerOptions& init = options_.initialization;
  if (wheels) {
    const Vec3 w_O(0.0, 0.0, (*wheels)(2));
    const Vec3 v_G_I = R_G_O * in.v_wheels_O - x.R_G_I * (calib_.T_I_O.R * w_O).cross(calib_.T_I_O.p);
    state_->resetVelocity(v_G_I, init.sigma_velocity_moving * init.sigma_velocity_moving);
  } else {
    const double sigma = in.speed_limit_m_s / 3.0;
    state_->resetVelocity(Vec3::Zero(), sigma * sigma);
  }
  widenAfterDivergence();
  ++counters_.divergence_recoveries;
  event(t_ns, "divergence: " + why + (wheels ? ": velocity re-initialized from the wheels" : ": velocity re-initialized to 0 (no wheel speed)") +
                 ", attitude, IMU-bias and xi covariances widened");
}

void Estimator::widenAfterDivergence() {
  const InitializerOptions& init = options_.initialization;
  auto widen = [&](int offset, int size, double sigma) {
    state_->addProcessNoise({StateLayout::kImuOffset + offset, size}, VecX::Constant(size, sigma * sigma));
  };
  widen(ImuErr::kTheta, 3, init.sigma_roll_pitch);
  widen(ImuErr::kBg, 3, init.sigma_gyro_bias_moving);
  widen(ImuErr::kBa, 3, init.sigma_accel_bias);
  if (options_.kinematics.mode == KinematicsMode::kXi)
    state_->addProcessNoise(State::xiBlock(), options_.kinematics.xi_prior_sigma.array().square().matrix());
}

bool Estimator::recoverStillDivergence(TimeNs t_ns, const Vec3& mean_w_m) {
  // The IMU and the wheels say still (detectStill's tests); the filter's
  // velocity has run away (a wheel-inertial run reached a stop at 1.1 m/s,
  // and the update through that innovation made it 4.6 km/s one keyframe
  // later: docs/health.md "A still robot the filter thinks moving"). Instead
  // the velocity is the still robot's and the rest is widened as in
  // checkDivergence; the still update then repairs the gyro bias. Two tests,
  // because healthy runs reach stops with a NIS of 40-200 at a few cm/s (an
  // overconfident velocity, which the update itself repairs): the speed
  // must also be a divergence by checkDivergence's measure, the wheels'
  // speed being 0 here.
  const double speed = state_->imu().v_G_I.norm();
  if (!(speed > options_.divergence.speed_abs_m_s)) return false;
  const double nis = zeroVelocityNis(*state_, mean_w_m, options_.zupt);
  if (!(nis > zupt_gate_nis_)) return false;
  std::ostringstream msg;
  msg << "divergence: still by the IMU and the wheels, but the filter moves at " << speed
      << " m/s (the zero-velocity update's NIS " << nis << ")";
  if (!options_.divergence.enabled) {
    event(t_ns, msg.str() + " (recovery disabled: filter.health.divergence_recovery)");
    return false;
  }
  const double sigma_v = options_.initialization.sigma_velocity_moving;
  state_->resetVelocity(Vec3::Zero(), sigma_v * sigma_v);
  widenAfterDivergence();
  divergence_.reset();
  ++counters_.divergence_recoveries;
  event(t_ns, msg.str() + ": velocity re-initialized to 0, attitude, IMU-bias and xi covariances widened");
  return true;
}

void Estimator::trimBuffers() {
  // IMU: what the still window needs behind the state time. Wheels: from the
  // last keyframe (the next odometry interval starts there) or the still window.
  const TimeNs keep_imu = state_->timeNs() - fromSeconds(still_window_s_ + 0.1);
  const TimeNs keep_wheels =
      std::min(last_keyframe_ns_, state_->timeNs() - fromSeconds(still_window_s_ + 0.1)) - fromSeconds(0.05);
  auto trim = [](auto& buffer, TimeNs keep_from) {
    // Keep one sample before keep_from so interpolation at keep_from works.
    auto it = std::lower_bound(buffer.begin(), buffer.end(), keep_from,
                               [](const auto& s, TimeNs t) { return s.t_ns < t; });
    if (it != buffer.begin()) --it;
    // Erase in chunks: front erases on a vector are O(n).
    if (it - buffer.begin() > 256) buffer.erase(buffer.begin(), it);
  };
  trim(imu_, keep_imu);
  trim(wheels_, keep_wheels);
}

void Estimator::event(TimeNs t_ns, std::string_view what) {
  if (events_.size() >= kMaxEvents) return;
  std::string text;
  if (!event_text_pool_.empty()) {
    text = std::move(event_text_pool_.back());
    event_text_pool_.pop_back();
  }
  text.assign(what);
  events_.push_back({t_ns, std::move(text)});
}

}  // namespace skidvio
