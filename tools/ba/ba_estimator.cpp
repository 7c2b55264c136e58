#include "tools/ba/ba_estimator.h"

#include <chrono>
#include <sstream>
#include <stdexcept>

#include "core/sample_window.h"
#include "filter/camera_time_offset.h"
#include "filter/path_scale_check.h"
#include "tools/ba/sliding_window.h"

namespace skidvio::ba {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Appends a finite sample that comes after the buffer's last; false: dropped.
template <class Sample>
bool appendInOrder(std::vector<Sample>& buffer, const Sample& s, bool finite) {
  if (!finite || (!buffer.empty() && s.t_ns <= buffer.back().t_ns)) return false;
  buffer.push_back(s);
  return true;
}

}  // namespace

WindowOptions windowOptions(const EstimatorOptions& o, const BaOptions& ba, const Calibration& calib,
                            double max_wheel_gap_s) {
  WindowOptions w;
  w.ba = ba;
  w.mode = o.kinematics.mode;
  w.sigma_xi_rw = o.propagation.sigma_xi_rw;
  w.odometry_noise = o.odometry.noise;
  w.denoised_xi_jacobian = o.odometry.denoised_xi_jacobian;
  w.common_mode_bias_compensation = o.odometry.common_mode_bias_compensation;
  w.max_wheel_gap_s = max_wheel_gap_s;
  w.manifold = o.manifold;
  w.zero_velocity = o.zupt;
  w.pixel_sigma = o.msckf.pixel_sigma;
  w.focal_px = calib.camera ? calib.camera->intrinsics().fx : 1.0;
  w.triangulation = o.msckf.triangulation;
  w.camera_time_offset = o.camera_time_offset;
  w.camera_time_offset.estimate = o.camera_time_offset.estimate && o.use_camera;
  return w;
}

BaEstimator::BaEstimator(const EstimatorOptions& options, const BaOptions& ba, const Calibration& calibration)
    : options_(options), ba_(ba), calib_(calibration), propagator_(options.propagation) {
  if (options_.use_camera && !calib_.camera)
    throw std::invalid_argument("ba: the camera is enabled but no camera model was given");
  const XiOptions& k = options_.kinematics;
  validateXi(k.mode == KinematicsMode::kXi ? k.xi_prior : differentialDriveXi(k.track_width_m));
  // Limits from the configured rates (the filter follows the measured ones,
  // which agree with these on every dataset the BA is compared on).
  const SamplingLimitOptions& s = options_.sampling;
  const double dt_imu = 1.0 / s.imu_rate_hz, dt_wheel = 1.0 / s.wheel_rate_hz;
  still_window_s_ = std::max({options_.still_window_s, s.still_imu_samples * dt_imu, s.still_wheel_samples * dt_wheel});
  init_window_s_ = std::max({options_.init_window_s, s.init_imu_samples * dt_imu, s.init_wheel_samples * dt_wheel});
  max_wheel_gap_s_ = s.wheel_max_gap_s > 0.0 ? s.wheel_max_gap_s : s.wheel_gap_spacings * dt_wheel;
  propagator_.setMaxGapS(s.imu_max_gap_s > 0.0 ? s.imu_max_gap_s : s.imu_gap_spacings * dt_imu);
  still_ = options_.initialization.still;
  if (still_.recent_s > 0.0)
    still_.recent_s = std::max({still_.recent_s, s.recent_imu_samples * dt_imu, s.recent_wheel_samples * dt_wheel});
}

BaEstimator::~BaEstimator() = default;

void BaEstimator::event(TimeNs t_ns, const std::string& what) {
  if (events_.size() < Estimator::kMaxEvents) events_.push_back({t_ns, what});
}

void BaEstimator::addImu(const ImuSample& s) {
  ++counters_.imu_samples;
  if (!appendInOrder(imu_, s, s.w_m.allFinite() && s.a_m.allFinite())) {
    ++counters_.imu_dropped;
    return;
  }
  if (!initialized()) return tryInitialize();
  processPending();
}

void BaEstimator::addWheel(const WheelSample& s) {
  ++counters_.wheel_samples;
  if (!appendInOrder(wheels_, s, std::isfinite(s.v_left) && std::isfinite(s.v_right))) {
    ++counters_.wheel_dropped;
    return;
  }
  wheel_noise_.add(s);
  // Without a camera the wheels' clock drives the keyframes (wheel-inertial).
  if (initialized() && !options_.use_camera && !pending_) request(s.t_ns, std::nullopt);
}

void BaEstimator::addFrame(const FeatureFrame& frame) {
  ++counters_.frames;
  if (last_frame_ns_ >= 0 && frame.t_ns <= last_frame_ns_) {
    ++counters_.frames_dropped;
    return;
  }
  last_frame_ns_ = frame.t_ns;
  if (!options_.use_camera || !initialized()) return;
  if (pending_) {
    // The IMU is a little behind the previous request: do it with what there is.
    const PendingKeyframe p = *pending_;
    pending_.reset();
    processKeyframe(p);
  }
  if (!request(frame.t_ns, frame)) ++counters_.frames_skipped;
}

bool BaEstimator::request(TimeNs t_ns, const std::optional<FeatureFrame>& frame) {
  bool still = false;
  const KeyframeReason reason = decide(t_ns, &still);
  if (reason == KeyframeReason::kNone) return false;
  pending_ = PendingKeyframe{t_ns, frame, reason, still};
  processPending();
  return true;
}

bool BaEstimator::wantsFrame(TimeNs t_ns) const {
  bool still = false;
  return options_.use_camera && initialized() && decide(t_ns, &still) != KeyframeReason::kNone;
}

void BaEstimator::finish() {
  if (!pending_ || !initialized()) return;
  const PendingKeyframe p = *pending_;
  pending_.reset();
  processKeyframe(p);
}

std::vector<KeyframeEstimate> BaEstimator::takeEstimates() {
  std::vector<KeyframeEstimate> out;
  out.swap(estimates_);
  return out;
}

Vec3 BaEstimator::gyroBias() const { return window_ ? window_->newest().imuState().b_g : Vec3::Zero(); }

std::optional<StampedPose> BaEstimator::predictedPoseAtLatestImu() {
  if (!window_ || imu_.empty()) return std::nullopt;
  const WindowKeyframe& kf = window_->newest();
  const ImuState& x = imu_rate_.predict(kf.imuState(), kf.t_ns, imu_, propagator_);
  return StampedPose{imu_rate_.timeNs(), x.pose() * calib_.T_I_O};
}

void BaEstimator::tryInitialize() {
  const XiOptions& k = options_.kinematics;
  const Xi xi = k.mode == KinematicsMode::kXi ? k.xi_prior : differentialDriveXi(k.track_width_m);
  InitializerOptions init_options = options_.initialization;
  init_options.still = still_;
  init_ = initializeFromRecent(imu_, wheels_, init_window_s_, calib_.T_I_O, xi, init_options);
  if (!init_) return;
  last_keyframe_ns_ = init_->t_ns;
  std::ostringstream msg;
  msg << "initialized " << (init_->from_motion ? "in motion" : "at rest") << " from " << init_->stats.imu_samples
      << " IMU samples";
  event(init_->t_ns, msg.str());
}

bool BaEstimator::isStill(TimeNs t_ns) const {
  const TimeNs t0 = t_ns - fromSeconds(still_window_s_);
  if (imu_.empty() || wheels_.empty() || imu_.front().t_ns > t0 || wheels_.front().t_ns > t0) return false;
  return detectStill(samplesBetween(imu_, t0, t_ns), samplesBetween(wheels_, t0, t_ns), still_).still;
}

KeyframeReason BaEstimator::decide(TimeNs t_ns, bool* still_out) const {
  if (!initialized() || t_ns <= last_keyframe_ns_) return KeyframeReason::kNone;
  if (!window_) return KeyframeReason::kMaxInterval;  // the first keyframe
  // The filter's policy (Estimator::decide): odometer motion since the last keyframe.
  MotionSinceKeyframe motion;
  motion.elapsed_s = toSeconds(t_ns - last_keyframe_ns_);
  motion.still = options_.use_zupt && isStill(t_ns);
  *still_out = motion.still;
  if (!wheels_.empty()) {
    const TimeNs t_end = std::min(t_ns, wheels_.back().t_ns);
    if (t_end > last_keyframe_ns_) {
      const OdometryIncrement inc = preintegrateWheels(wheels_, last_keyframe_ns_, t_end,
                                                       window_->xiOf(window_->newest()), options_.odometry.noise);
      motion.distance_m = inc.distance_m;
      motion.yaw_rad = inc.yaw_rad;
    }
  }
  const KeyframeReason reason = keyframeDecision(motion, options_.keyframes);
  if (reason != KeyframeReason::kNone || !motion.still) return reason;
  // Parked: one keyframe at the stop, then one per ba.still_keyframe_interval_s
  // (at most filter.keyframe.max_still_interval_s), each with its zero-velocity
  // factor (the filter makes a zero-velocity update every 0.1 s instead).
  if (!last_keyframe_still_ && motion.elapsed_s >= options_.keyframes.min_interval_s)
    return KeyframeReason::kMaxInterval;
  if (motion.elapsed_s >= std::min(options_.max_still_interval_s, ba_.still_keyframe_interval_s))
    return KeyframeReason::kMaxInterval;
  return KeyframeReason::kNone;
}

void BaEstimator::processPending() {
  if (!pending_ || imu_.empty() || imu_.back().t_ns < pending_->t_ns) return;
  // A camera keyframe with t_d estimated waits for the second half of the
  // capture Jacobian's rate window, as the filter's (Estimator::processPending).
  if (pending_->frame && options_.use_camera && options_.camera_time_offset.estimate &&
      !rateWindowComplete(imu_, pending_->t_ns, options_.camera_time_offset.rate_window_s))
    return;
  const PendingKeyframe p = *pending_;
  pending_.reset();
  processKeyframe(p);
}

void BaEstimator::startWindow(TimeNs t_ns) {
  // The initializer's state and covariance carried to the first keyframe.
  const ImuPropagation prop = propagator_.propagateImu(init_->imu, init_->imu, imu_, init_->t_ns, t_ns);
  const Mat15 P = prop.Phi * init_->P * prop.Phi.transpose() + prop.Qd;
  const XiOptions& k = options_.kinematics;
  Xi xi = differentialDriveXi(k.track_width_m);
  MatX P_xi = MatX::Zero(0, 0);
  if (k.mode == KinematicsMode::kXi) {
    xi = k.xi_prior;
    P_xi = k.xi_prior_sigma.array().square().matrix().asDiagonal();
  } else if (k.mode == KinematicsMode::kOrdinaryB) {
    P_xi = MatX::Constant(1, 1, k.track_width_sigma_m * k.track_width_sigma_m);
  }
  std::optional<ManifoldPrior> m_prior;
  if (options_.manifold.enabled) m_prior = manifoldPrior(prop.imu.pose() * calib_.T_I_O, options_.manifold);
  window_ = std::make_unique<SlidingWindow>(windowOptions(options_, ba_, calib_, max_wheel_gap_s_), propagator_,
                                            calib_.T_I_O, calib_.T_I_C);
  window_->start(t_ns, prop.imu, P, xi, P_xi, m_prior);
}

void BaEstimator::processKeyframe(const PendingKeyframe& p) {
  if (p.t_ns <= last_keyframe_ns_ && window_) return;
  const Clock::time_point t_start = Clock::now();
  KeyframeTiming timing;
  static const std::vector<WheelSample> kNoWheels;
  if (!window_) {
    startWindow(p.t_ns);
  } else {
    if (const std::optional<double> density = wheel_noise_.density()) window_->setMeasuredSpeedDensity(*density);
    window_->addKeyframe(p.t_ns, imu_, options_.use_wheels ? wheels_ : kNoWheels);
    if (window_->newest().odometry) {
      ++counters_.odometry_applied;
    } else if (options_.use_wheels) {
      ++counters_.odometry_gaps;
    }
  }
  if (window_->newest().manifold) ++counters_.manifold_applied;
  if (p.still) {
    const TimeNs t0 = p.t_ns - fromSeconds(still_window_s_);
    window_->addZeroVelocity(detectStill(samplesBetween(imu_, t0, p.t_ns), samplesBetween(wheels_, t0, p.t_ns), still_).mean_w_m);
    ++counters_.zero_velocity_updates;
  }
  if (p.frame && calib_.camera) {
    std::vector<std::pair<std::int64_t, Vec2>> observations;
    for (const FeatureObservation& f : p.frame->features) {
      const std::optional<Vec2> xy = calib_.camera->undistort(f.uv);
      if (!xy) {
        ++counters_.undistort_failed;
        continue;
      }
      observations.emplace_back(f.feature_id, *xy);
    }
    // d(capture pose)/d(t_d) at the stamp, with the mean gyro rate over the
    // rate window, as the filter's clone (captureJacobianNow).
    const ImuState x = window_->newest().imuState();
    const Vec3 w_m = gyroRateAround(imu_, p.t_ns, options_.camera_time_offset.rate_window_s);
    window_->addObservations(observations, captureTimeJacobian(w_m - x.b_g, x.v_G_I));
  }
  timing.propagation_ms = msSince(t_start);

  Clock::time_point t_stage = Clock::now();
  // Outliers are removed after the gate: the solve with a slip in it is redone.
  SolveReport solve = window_->solve(/*remove_outliers=*/false);
  if (gateNewestOdometry(p.t_ns)) solve = window_->solve(/*remove_outliers=*/false);
  solve.outliers_removed = window_->removeOutliers();
  solve.landmarks = static_cast<int>(window_->landmarkCount());
  solve.reprojections = window_->reprojectionCount();
  timing.msckf_ms = msSince(t_stage);
  counters_.msckf_features_used += solve.landmarks;

  t_stage = Clock::now();
  if (static_cast<int>(window_->size()) > ba_.window_keyframes) window_->marginalizeOldest();
  KeyframeEstimate e = makeEstimate(p);
  timing.manifold_ms = msSince(t_stage);
  if (last_estimate_p_G_O_ && options_.use_wheels) {
    const double step_m = (e.T_G_O.p - *last_estimate_p_G_O_).head<2>().norm();
    if (path_scale_.add(step_m, rawWheelDistance(wheels_, last_keyframe_ns_, p.t_ns))) {
      std::ostringstream msg;
      msg << "path scale: the estimate drove " << path_scale_.lastRatio()
          << " times what the mean track speed drives over the last stretch (alphas far from 1: a collapsed "
             "estimate, or wheel speeds in a wrong unit or scale; the BA does not repair it)";
      event(p.t_ns, msg.str());
    }
  }

  last_keyframe_ns_ = p.t_ns;
  last_keyframe_still_ = p.still;
  ++counters_.keyframes;
  if (!p.frame) ++counters_.wheel_keyframes;
  timing.total_ms = msSince(t_start);
  e.timing = timing;
  e.msckf.used = solve.landmarks;
  e.msckf.candidates = solve.reprojections;
  e.msckf.gated_out = solve.outliers_removed;
  last_estimate_p_G_O_ = e.T_G_O.p;
  estimates_.push_back(e);
  trimBuffers();
}

bool BaEstimator::gateNewestOdometry(TimeNs t_ns) {
  // The filter's gate and release rule (OdometryUpdateOptions::chi2_multiplier,
  // release_xi_after_rejections): intervals whose wheels disagree with the
  // solved trajectory beyond the 95 % gate are slips; this many in a row are
  // a terrain change.
  const OdometryUpdateOptions& o = options_.odometry;
  const std::optional<double> d2 = window_->newestOdometryMahalanobis();
  if (!d2) return false;
  if (*d2 <= o.chi2_multiplier * chi2_.threshold(6)) {
    consecutive_odometry_outliers_ = 0;
    return false;
  }
  ++counters_.odometry_gated_out;
  ++consecutive_odometry_outliers_;
  const auto streak = static_cast<std::size_t>(o.release_xi_after_rejections);
  const bool may_release = options_.kinematics.mode == KinematicsMode::kXi && o.release_xi_after_rejections > 0;
  // The first of the streak's intervals used the xi of the keyframe that
  // starts it: the walk into that keyframe takes the step (if the window
  // still holds it).
  if (!may_release || consecutive_odometry_outliers_ < o.release_xi_after_rejections ||
      !window_->releaseXiWalk(streak, o.xi_release_sigma)) {
    if (!ba_.odometry_gate) return false;
    window_->rejectNewestOdometry();
    --counters_.odometry_applied;
    event(t_ns, "odometry constraint rejected by the gate (slip?)");
    return true;
  }
  consecutive_odometry_outliers_ = 0;
  // A terrain change, not slips: the intervals the gate took out count again.
  if (ba_.odometry_gate) counters_.odometry_applied += window_->restoreRejectedOdometry(streak);
  ++counters_.xi_releases;
  event(t_ns, "wheels disagree persistently (terrain change?): xi's walk released");
  return true;
}

KeyframeEstimate BaEstimator::makeEstimate(const PendingKeyframe& p) const {
  const WindowKeyframe& kf = window_->newest();
  const ImuState x = kf.imuState();
  KeyframeEstimate e;
  e.t_ns = kf.t_ns;
  e.T_G_O = x.pose() * calib_.T_I_O;
  e.v_G_I = x.v_G_I;
  e.b_g = x.b_g;
  e.b_a = x.b_a;
  e.xi = window_->xiOf(kf);
  e.camera_time_offset_s = window_->cameraTimeOffset();
  if (ba_.covariance) {
    Mat6 P_I;
    Mat5 P_xi;
    double var_t_d = 0.0;
    window_->newestCovariance(&P_I, &P_xi, &var_t_d);
    if (window_->estimatesCameraTimeOffset()) e.camera_time_offset_sigma_s = std::sqrt(std::max(0.0, var_t_d));
    // [dtheta_O; dp_G_O] = J [dtheta_I; dp_G_I] (as the filter's estimate).
    Mat6 J = Mat6::Zero();
    J.block<3, 3>(kPoseRotOffset, kPoseRotOffset) = calib_.T_I_O.R.transpose();
    J.block<3, 3>(kPosePosOffset, kPoseRotOffset) = -x.R_G_I * skew(calib_.T_I_O.p);
    J.block<3, 3>(kPosePosOffset, kPosePosOffset) = Mat3::Identity();
    e.P_O = J * P_I * J.transpose();
    e.xi_sigma = P_xi.diagonal().cwiseMax(0.0).cwiseSqrt();
  }
  e.xi_degenerate = false;
  e.reason = p.reason;
  e.from_camera = p.frame.has_value();
  e.num_clones = static_cast<int>(window_->size());
  return e;
}

void BaEstimator::trimBuffers() {
  // The window keeps its own samples per interval: the buffers start at the
  // newest keyframe (next interval) less the still window.
  const TimeNs keep = last_keyframe_ns_ - fromSeconds(still_window_s_ + 0.1);
  auto trim = [keep](auto& buffer) {
    auto it = std::lower_bound(buffer.begin(), buffer.end(), keep,
                               [](const auto& s, TimeNs t) { return s.t_ns < t; });
    if (it != buffer.begin()) --it;
    if (it - buffer.begin() > 256) buffer.erase(buffer.begin(), it);
  };
  trim(imu_);
  trim(wheels_);
}

}  // namespace skidvio::ba
