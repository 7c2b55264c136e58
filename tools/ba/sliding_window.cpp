#include "tools/ba/sliding_window.h"

#include <ceres/ordered_groups.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "filter/manifold_anchor.h"
#include "filter/triangulation.h"
#include "tools/ba/capture_time_reprojection.h"
#include "tools/ba/marginalization.h"

namespace skidvio::ba {
namespace {

std::unique_ptr<ceres::LossFunction> makeLoss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::kHuber: return std::make_unique<ceres::HuberLoss>(scale);
    case RobustLoss::kCauchy: return std::make_unique<ceres::CauchyLoss>(scale);
    case RobustLoss::kNone: break;
  }
  return nullptr;
}

// The samples covering [t0, t1] with one beyond each end (for interpolation there).
template <class Sample>
std::vector<Sample> samplesCovering(const std::vector<Sample>& buffer, TimeNs t0_ns, TimeNs t1_ns) {
  auto first = std::lower_bound(buffer.begin(), buffer.end(), t0_ns,
                                [](const Sample& s, TimeNs t) { return s.t_ns < t; });
  if (first != buffer.begin()) --first;
  auto last = std::upper_bound(first, buffer.end(), t1_ns, [](TimeNs t, const Sample& s) { return t < s.t_ns; });
  if (last != buffer.end()) ++last;
  return std::vector<Sample>(first, last);
}

}  // namespace

SlidingWindow::SlidingWindow(const WindowOptions& options, const ImuPropagator& propagator, const Pose& T_I_O,
                             const Pose& T_I_C)
    : options_(options), propagator_(propagator), T_I_O_(T_I_O), T_I_C_(T_I_C) {
  // The reprojection residual is whitened by the pixel sigma: its loss scale is in sigmas.
  reprojection_loss_ = makeLoss(options.ba.reprojection_loss, options.ba.reprojection_loss_px / options.pixel_sigma);
  odometry_loss_ = makeLoss(options.ba.odometry_loss, options.ba.odometry_loss_sigma);
  xi_walk_loss_ = makeLoss(options.ba.xi_walk_loss, options.ba.xi_walk_loss_sigma);
}

SlidingWindow::~SlidingWindow() = default;

Xi SlidingWindow::xiOf(const WindowKeyframe& kf) const {
  return Eigen::Map<const Xi>(options_.mode == KinematicsMode::kXi ? kf.xi : shared_xi_);
}

ParameterBlock SlidingWindow::poseBlock(WindowKeyframe& kf) const { return {kf.pose, kPoseParamSize, &pose_manifold_}; }
ParameterBlock SlidingWindow::speedBiasBlock(WindowKeyframe& kf) const { return {kf.speed_bias, SpeedBias::kSize}; }
ParameterBlock SlidingWindow::manifoldBlock(WindowKeyframe& kf) const { return {kf.m, kManifoldSize}; }
ParameterBlock SlidingWindow::landmarkBlock(WindowLandmark& lm) const {
  return options_.ba.landmark_bearing ? ParameterBlock{lm.abr, 3, nullptr, false, true}
                                      : ParameterBlock{&lm.abr[2], 1, nullptr, false, true};
}

ParameterBlock SlidingWindow::timeOffsetBlock() const { return {const_cast<double*>(time_offset_), 1}; }

std::unique_ptr<ceres::CostFunction> SlidingWindow::makeReprojection(const WindowLandmark& lm,
                                                                     const WindowKeyframe& target,
                                                                     const Vec2& xy_target) const {
  const double sigma = options_.pixel_sigma / options_.focal_px;
  std::unique_ptr<ceres::CostFunction> f;
  if (options_.ba.landmark_bearing) {
    f = std::make_unique<BearingReprojectionFactor>(xy_target, T_I_C_, sigma);
  } else {
    f = std::make_unique<ReprojectionFactor>(Vec2(lm.abr[0], lm.abr[1]), xy_target, T_I_C_, sigma);
  }
  if (!options_.camera_time_offset.estimate) return f;
  return std::make_unique<CaptureTimeReprojection>(std::move(f), lm.host->d_capture_d_time_offset,
                                                   target.d_capture_d_time_offset);
}

std::vector<ParameterBlock> SlidingWindow::observationBlocks(WindowLandmark& lm,
                                                             const WindowLandmark::Observation& o) const {
  std::vector<ParameterBlock> blocks = {poseBlock(*lm.host), poseBlock(*o.keyframe), landmarkBlock(lm)};
  if (options_.camera_time_offset.estimate) blocks.push_back(timeOffsetBlock());
  return blocks;
}

double SlidingWindow::landmarkDepth(const WindowLandmark& lm, const WindowKeyframe& kf) const {
  const Vec3 p_Ch = Vec3(lm.abr[0], lm.abr[1], 1.0) / lm.abr[2];
  return ((poseFromParams(kf.pose) * T_I_C_).inverse() * ((poseFromParams(lm.host->pose) * T_I_C_) * p_Ch)).z();
}

ParameterBlock SlidingWindow::xiBlock(WindowKeyframe& kf) const {
  switch (options_.mode) {
    case KinematicsMode::kXi: return {kf.xi, kXiSize};
    case KinematicsMode::kOrdinaryB:
      return {const_cast<double*>(shared_xi_), kXiSize, &xi_direction_manifold_};
    case KinematicsMode::kOrdinary: break;
  }
  return {const_cast<double*>(shared_xi_), kXiSize, nullptr, true};
}

void SlidingWindow::start(TimeNs t_ns, const ImuState& x, const Mat15& P, const Xi& xi, const MatX& P_xi,
                          const std::optional<ManifoldPrior>& manifold_prior) {
  auto kf = std::make_unique<WindowKeyframe>();
  kf->t_ns = t_ns;
  imuStateToParams(x, kf->pose, kf->speed_bias);
  Eigen::Map<Xi>(kf->xi) = xi;
  Eigen::Map<Xi>{shared_xi_} = xi;
  std::vector<ParameterBlock> blocks = {poseBlock(*kf), speedBiasBlock(*kf)};
  std::vector<MatX> covariances = {P};
  const ParameterBlock xi_block = xiBlock(*kf);
  if (xi_block.tangentSize() > 0) {
    blocks.push_back(xi_block);
    covariances.push_back(P_xi);
  }
  if (options_.camera_time_offset.estimate) {
    time_offset_[0] = 0.0;
    blocks.push_back(timeOffsetBlock());
    const double sigma = options_.camera_time_offset.sigma_s;
    covariances.push_back(MatX::Constant(1, 1, sigma * sigma));
  }
  if (options_.manifold.enabled && manifold_prior) {
    kf->anchor = manifold_prior->anchor;
    Eigen::Map<Vec6>(kf->m) = manifold_prior->m;
    blocks.push_back(manifoldBlock(*kf));
    covariances.push_back(manifold_prior->P_m);
    kf->manifold = std::make_unique<ManifoldFactor>(T_I_O_, kf->anchor, options_.manifold.sigma_position_m,
                                                    options_.manifold.sigma_normal_rad);
  }
  int n = 0;
  for (const MatX& C : covariances) n += static_cast<int>(C.rows());
  MatX C = MatX::Zero(n, n);
  int offset = 0;
  for (const MatX& Ci : covariances) {
    C.block(offset, offset, Ci.rows(), Ci.cols()) = Ci;
    offset += static_cast<int>(Ci.rows());
  }
  prior_ = gaussianPrior(std::move(blocks), C);
  keyframes_.push_back(std::move(kf));
}

std::unique_ptr<ImuFactor> SlidingWindow::makeImuFactor(const WindowKeyframe& from, const WindowKeyframe& to) const {
  const ImuState x = from.imuState();
  return std::make_unique<ImuFactor>(preintegrateImu(propagator_, to.imu_samples, from.t_ns, to.t_ns, x.b_g, x.b_a),
                                     propagator_.gravity());
}

void SlidingWindow::makeOdometryFactor(const WindowKeyframe& from, WindowKeyframe& to) const {
  to.odometry.reset();
  to.odometry_compensation.reset();
  const std::vector<WheelSample>& w = to.wheel_samples;
  if (w.size() < 2) return;
  OdometryIncrement inc = preintegrateWheels(w, from.t_ns, to.t_ns, xiOf(from), options_.odometry_noise);
  inc.t_begin_ns = from.t_ns;
  inc.t_end_ns = to.t_ns;
  if (inc.max_gap_s > options_.max_wheel_gap_s) return;
  std::optional<CommonModeSpeedNoise> common_mode;
  if (options_.denoised_xi_jacobian) {
    // The yaw of the keyframes' estimates, not the wheels' (errors in variables,
    // docs/odometry_constraint.md "Denoised xi Jacobian"), as the filter's update.
    const Mat3 R_G_O0 = poseFromParams(from.pose).R * T_I_O_.R;
    const Mat3 R_G_O1 = poseFromParams(to.pose).R * T_I_O_.R;
    const Vec2 o = denoisedSpeeds(w, inc, Log(R_G_O0.transpose() * R_G_O1).z());
    inc.d_pose_d_xi = constantSpeedIncrement(inc, o).d_pose_d_xi;
    if (options_.common_mode_bias_compensation)
      common_mode = commonModeSpeedNoise(inc, o, std::min(options_.odometry_noise.speed_density, measured_speed_density_));
  }
  to.odometry = std::make_unique<OdometryFactor>(inc, T_I_O_, options_.ba.odometry_floor_sigma);
  if (common_mode) {
    const Vec5 gradient = commonModeCompensationGradient(*common_mode, to.odometry->sqrtInformation());
    if (gradient.allFinite() && gradient.norm() > 0.0)
      to.odometry_compensation = std::make_unique<LinearCostTerm>(gradient, inc.xi_lin);
  }
}

void SlidingWindow::addKeyframe(TimeNs t_ns, const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels) {
  WindowKeyframe& prev = *keyframes_.back();
  auto kf = std::make_unique<WindowKeyframe>();
  kf->t_ns = t_ns;
  kf->imu_samples = samplesCovering(imu, prev.t_ns, t_ns);
  kf->wheel_samples = samplesCovering(wheels, prev.t_ns, t_ns);
  const ImuState x = propagator_.predictMean(prev.imuState(), kf->imu_samples, prev.t_ns, t_ns);
  imuStateToParams(x, kf->pose, kf->speed_bias);
  std::copy(prev.xi, prev.xi + kXiSize, kf->xi);
  const double dt = toSeconds(t_ns - prev.t_ns);
  kf->imu = makeImuFactor(prev, *kf);
  makeOdometryFactor(prev, *kf);
  if (options_.mode == KinematicsMode::kXi) kf->xi_walk = std::make_unique<XiRandomWalkFactor>(options_.sigma_xi_rw, dt);
  if (options_.manifold.enabled && prev.manifold) {
    // The new anchor on the surface under the predicted odometer origin (c = 0
    // there), m carried over exactly (filter/manifold_anchor.h).
    const Vec3 p_G_O = (x.pose() * T_I_O_).p;
    const ManifoldReanchoring re = reanchorManifold(Eigen::Map<const Vec6>(prev.m), prev.anchor, p_G_O.head<2>());
    kf->anchor = re.anchor;
    Eigen::Map<Vec6>(kf->m) = re.m;
    const double distance = kf->odometry ? kf->odometry->increment().distance_m
                                         : (p_G_O - (prev.imuState().pose() * T_I_O_).p).head<2>().norm();
    const Vec6 var = options_.manifold.sigma_rw_per_sqrt_s.cwiseAbs2() * dt +
                     options_.manifold.sigma_rw_per_sqrt_m.cwiseAbs2() * distance;
    // A floor keeps the walk's whitening finite when both walks are off.
    kf->m_walk = std::make_unique<ManifoldRandomWalkFactor>(kf->anchor.p_G_A - prev.anchor.p_G_A,
                                                            var.cwiseMax(1e-16).cwiseSqrt());
    kf->manifold = std::make_unique<ManifoldFactor>(T_I_O_, kf->anchor, options_.manifold.sigma_position_m,
                                                    options_.manifold.sigma_normal_rad);
  }
  keyframes_.push_back(std::move(kf));
}

void SlidingWindow::addZeroVelocity(const Vec3& mean_w_m) {
  keyframes_.back()->zero_velocity = std::make_unique<ZeroVelocityFactor>(
      mean_w_m, options_.zero_velocity.sigma_velocity, options_.zero_velocity.sigma_gyro);
}

void SlidingWindow::addObservations(const std::vector<std::pair<std::int64_t, Vec2>>& observations,
                                    const Vec6& d_capture_d_time_offset) {
  WindowKeyframe& kf = *keyframes_.back();
  kf.d_capture_d_time_offset = d_capture_d_time_offset;
  for (const auto& [id, xy] : observations) {
    kf.observations[id] = xy;
    const auto lm = landmarks_.find(id);
    if (lm != landmarks_.end()) {
      WindowLandmark& l = *lm->second;
      l.observations.push_back({&kf, makeReprojection(l, kf, xy)});
      continue;
    }
    tracks_[id].push_back(&kf);
  }
  triangulateTracks();
}

void SlidingWindow::triangulateTracks() {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    const std::vector<WindowKeyframe*>& track = it->second;
    if (static_cast<int>(track.size()) < options_.ba.min_observations) {
      ++it;
      continue;
    }
    std::vector<CloneObservation> obs;
    for (WindowKeyframe* kf : track) obs.push_back({poseFromParams(kf->pose), kf->observations.at(it->first)});
    const TriangulationResult tri = triangulateFeature(obs, T_I_C_, options_.triangulation, 0);
    if (!tri.ok() || tri.p_A_f.z() <= 0.0) {
      ++it;
      continue;
    }
    auto lm = std::make_unique<WindowLandmark>();
    assignLandmarkSlot(*lm);
    lm->id = it->first;
    lm->host = track.front();
    const Vec2& xy_host = lm->host->observations.at(lm->id);
    lm->abr[0] = xy_host.x();
    lm->abr[1] = xy_host.y();
    lm->abr[2] = 1.0 / tri.p_A_f.z();
    if (options_.ba.landmark_bearing)
      lm->host_factor = std::make_unique<HostBearingFactor>(xy_host, options_.pixel_sigma / options_.focal_px);
    for (std::size_t i = 1; i < track.size(); ++i)
      lm->observations.push_back({track[i], makeReprojection(*lm, *track[i], track[i]->observations.at(lm->id))});
    landmarks_[lm->id] = std::move(lm);
    it = tracks_.erase(it);
  }
}

ResidualTerm SlidingWindow::withFirstEstimates(ResidualTerm term) const {
  if (!prior_ || !options_.ba.prior_fej) return term;
  std::vector<const double*> points;
  bool any = false;
  for (const ParameterBlock& b : term.blocks) {
    // Poses and speed-biases: the unobservable directions (global position
    // and yaw) move the poses and, by the yaw, the velocities (e_z x v); with
    // the velocities at their current values beside the poses' first
    // estimates the window gained yaw information (docs/ba.md). xi and m
    // linearized at a bad first estimate (xi starts 0.2 off) bias the window instead.
    const bool first_estimate =
        b.manifold == &pose_manifold_ || (!b.manifold && !b.landmark && b.ambient_size == SpeedBias::kSize);
    const std::vector<double>* x_lin = first_estimate ? prior_->linearizationPointOf(b.x) : nullptr;
    points.push_back(x_lin ? x_lin->data() : nullptr);
    any |= x_lin != nullptr;
  }
  if (!any) return term;
  fej_terms_.push_back(std::make_unique<FirstEstimateJacobians>(term.cost, points));
  term.cost = fej_terms_.back().get();
  return term;
}

void SlidingWindow::appendKeyframeTerms(std::size_t k, std::vector<ResidualTerm>& out) const {
  WindowKeyframe& kf = *keyframes_[k];
  auto add = [&](const ceres::CostFunction* cost, const ceres::LossFunction* loss, std::vector<ParameterBlock> blocks) {
    out.push_back(withFirstEstimates({cost, loss, std::move(blocks)}));
  };
  if (k > 0) {
    WindowKeyframe& prev = *keyframes_[k - 1];
    if (kf.imu) add(kf.imu.get(), nullptr, {poseBlock(prev), speedBiasBlock(prev), poseBlock(kf), speedBiasBlock(kf)});
    if (kf.odometry) add(kf.odometry.get(), odometry_loss_.get(), {poseBlock(prev), xiBlock(prev), poseBlock(kf)});
    if (kf.odometry_compensation) add(kf.odometry_compensation.get(), nullptr, {xiBlock(prev)});
    if (kf.xi_walk) add(kf.xi_walk.get(), xi_walk_loss_.get(), {xiBlock(prev), xiBlock(kf)});
    if (kf.m_walk) add(kf.m_walk.get(), nullptr, {manifoldBlock(prev), manifoldBlock(kf)});
  }
  if (kf.manifold) add(kf.manifold.get(), nullptr, {poseBlock(kf), manifoldBlock(kf)});
  if (kf.zero_velocity) add(kf.zero_velocity.get(), nullptr, {poseBlock(kf), speedBiasBlock(kf)});
}

void SlidingWindow::appendLandmarkTerms(WindowLandmark& lm, std::vector<ResidualTerm>& out) const {
  if (lm.host_factor) out.push_back({lm.host_factor.get(), reprojection_loss_.get(), {landmarkBlock(lm)}});
  for (const WindowLandmark::Observation& o : lm.observations)
    out.push_back(withFirstEstimates({o.factor.get(), reprojection_loss_.get(), observationBlocks(lm, o)}));
}

std::vector<ResidualTerm> SlidingWindow::terms() const {
  std::vector<ResidualTerm> out;
  if (prior_) out.push_back(prior_->term());
  for (std::size_t k = 0; k < keyframes_.size(); ++k) appendKeyframeTerms(k, out);
  for (const auto& [id, lm] : landmarks_) appendLandmarkTerms(*lm, out);
  return out;
}

int SlidingWindow::relinearize() {
  int count = 0;
  for (std::size_t k = 1; k < keyframes_.size(); ++k) {
    WindowKeyframe& prev = *keyframes_[k - 1];
    WindowKeyframe& kf = *keyframes_[k];
    const ImuState x = prev.imuState();
    if (kf.imu) {
      const ImuPreintegration& pre = kf.imu->preintegration();
      if ((x.b_g - pre.b_g_lin).cwiseAbs().maxCoeff() > options_.ba.relinearize_gyro_bias ||
          (x.b_a - pre.b_a_lin).cwiseAbs().maxCoeff() > options_.ba.relinearize_accel_bias) {
        kf.imu = makeImuFactor(prev, kf);
        ++count;
      }
    }
    if (kf.odometry &&
        (xiOf(prev) - kf.odometry->increment().xi_lin).cwiseAbs().maxCoeff() > options_.ba.relinearize_xi) {
      makeOdometryFactor(prev, kf);
      ++count;
    }
  }
  return count;
}

void SlidingWindow::copyValues(std::vector<double>& values, bool save) {
  if (save) values.clear();
  if (!save && values.size() != keyframes_.size() * (kPoseParamSize + SpeedBias::kSize + kXiSize + kManifoldSize) +
                                    landmarks_.size() * 3 + kXiSize + 1)
    throw std::logic_error("SlidingWindow: the window changed since the solve that would be undone");
  std::size_t i = 0;
  auto copy = [&](double* x, int n) {
    for (int k = 0; k < n; ++k, ++i) {
      if (save) {
        values.push_back(x[k]);
      } else {
        x[k] = values[i];
      }
    }
  };
  for (auto& kf : keyframes_) {
    copy(kf->pose, kPoseParamSize);
    copy(kf->speed_bias, SpeedBias::kSize);
    copy(kf->xi, kXiSize);
    copy(kf->m, kManifoldSize);
  }
  for (auto& [id, lm] : landmarks_) copy(lm->abr, 3);
  copy(shared_xi_, kXiSize);
  copy(time_offset_, 1);
}

SolveReport SlidingWindow::solve(bool remove_outliers) {
  SolveReport report;
  copyValues(values_before_solve_, true);
  report.relinearized = relinearize();
  fej_terms_.clear();
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  const std::vector<ResidualTerm> all = terms();
  for (const ResidualTerm& t : all) {
    std::vector<double*> blocks;
    for (const ParameterBlock& b : t.blocks) blocks.push_back(b.x);
    problem.AddResidualBlock(const_cast<ceres::CostFunction*>(t.cost), const_cast<ceres::LossFunction*>(t.loss),
                             blocks);
  }
  for (const ResidualTerm& t : all)
    for (const ParameterBlock& b : t.blocks) {
      if (b.constant) {
        problem.SetParameterBlockConstant(b.x);
      } else if (b.manifold && problem.GetManifold(b.x) == nullptr) {
        problem.SetManifold(b.x, const_cast<ceres::Manifold*>(b.manifold));
      }
    }
  if (options_.camera_time_offset.estimate && problem.HasParameterBlock(time_offset_)) {
    // The model is first order in t_d: keep it where it holds (the filter
    // resets an estimate beyond max_abs_s instead; a bound is the BA's way).
    problem.SetParameterLowerBound(time_offset_, 0, -options_.camera_time_offset.max_abs_s);
    problem.SetParameterUpperBound(time_offset_, 0, options_.camera_time_offset.max_abs_s);
  }

  ceres::Solver::Options solver;
  solver.max_num_iterations = options_.ba.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  // Tight tolerances: the iteration count is the budget (ba.max_iterations).
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-12;
  if (!landmarks_.empty()) {
    // Landmarks first: the Schur complement eliminates them. Ceres orders
    // the blocks of a group by address, so the landmarks come in their pool
    // slots' order and every other block is a group of its own, in the
    // order of the terms: the solve does not depend on where the heap put
    // things (it did: the same run gave ATE 3.5 and 5.4 m).
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (const auto& [id, lm] : landmarks_) ordering->AddElementToGroup(landmarkBlock(*lm).x, 0);
    int group = 1;
    for (const ResidualTerm& t : all)
      for (const ParameterBlock& b : t.blocks)
        if (!ordering->IsMember(b.x)) ordering->AddElementToGroup(b.x, group++);
    solver.linear_solver_ordering = ordering;
    solver.linear_solver_type = options_.ba.sparse_schur ? ceres::SPARSE_SCHUR : ceres::DENSE_SCHUR;
  } else {
    solver.linear_solver_type = options_.ba.sparse_schur ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_NORMAL_CHOLESKY;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  report.iterations = static_cast<int>(summary.iterations.size());
  report.initial_cost = summary.initial_cost;
  report.final_cost = summary.final_cost;
  report.converged = summary.termination_type == ceres::CONVERGENCE;
  for (auto& kf : keyframes_) {
    // Keep the stored quaternions unit length.
    Eigen::Map<Eigen::Quaterniond>(kf->pose + kPoseQuatOffset).normalize();
  }
  if (remove_outliers) report.outliers_removed = removeOutliers();
  report.landmarks = static_cast<int>(landmarks_.size());
  report.reprojections = reprojectionCount();
  return report;
}

void SlidingWindow::assignLandmarkSlot(WindowLandmark& lm) {
  if (free_landmark_slots_.empty()) {
    const int slots = static_cast<int>(landmark_values_.size() / 3);
    const int grown = std::max(256, 2 * slots);
    landmark_values_.resize(3 * static_cast<std::size_t>(grown));
    for (auto& [id, other] : landmarks_) other->abr = &landmark_values_[3 * static_cast<std::size_t>(other->slot)];
    // Highest first, so that the lowest slot is taken next.
    for (int i = grown - 1; i >= slots; --i) free_landmark_slots_.push_back(i);
  }
  lm.slot = free_landmark_slots_.back();
  free_landmark_slots_.pop_back();
  lm.abr = &landmark_values_[3 * static_cast<std::size_t>(lm.slot)];
}

SlidingWindow::LandmarkIterator SlidingWindow::eraseLandmark(LandmarkIterator it) {
  free_landmark_slots_.push_back(it->second->slot);
  return landmarks_.erase(it);
}

int SlidingWindow::reprojectionCount() const {
  int count = 0;
  for (const auto& [id, lm] : landmarks_) count += static_cast<int>(lm->observations.size());
  return count;
}

int SlidingWindow::removeOutliers() {
  const double limit = options_.ba.max_reprojection_error_px / options_.pixel_sigma;  // whitened
  int removed = 0;
  for (auto it = landmarks_.begin(); it != landmarks_.end();) {
    WindowLandmark& lm = *it->second;
    auto& obs = lm.observations;
    const double* block = landmarkBlock(lm).x;
    const auto bad = std::remove_if(obs.begin(), obs.end(), [&](const WindowLandmark::Observation& o) {
      // observationBlocks' order; t_d is read only by a CaptureTimeReprojection.
      const double* params[4] = {lm.host->pose, o.keyframe->pose, block, time_offset_};
      Vec2 r;
      o.factor->Evaluate(params, r.data(), nullptr);
      return lm.rho() <= 0.0 || landmarkDepth(lm, *o.keyframe) <= 0.0 || !r.allFinite() || r.norm() > limit;
    });
    removed += static_cast<int>(obs.end() - bad);
    obs.erase(bad, obs.end());
    if (obs.empty() || lm.rho() <= 0.0) {
      it = eraseLandmark(it);
    } else {
      ++it;
    }
  }
  return removed;
}

std::optional<double> SlidingWindow::newestOdometryMahalanobis() const {
  if (keyframes_.size() < 2 || !keyframes_.back()->odometry) return std::nullopt;
  WindowKeyframe& prev = *keyframes_[keyframes_.size() - 2];
  WindowKeyframe& kf = *keyframes_.back();
  fej_terms_.clear();
  // The Jacobians the solve used (first estimates where it did); fej_terms_
  // keeps the wrapper alive.
  const ResidualTerm term = withFirstEstimates({kf.odometry.get(), nullptr, {poseBlock(prev), xiBlock(prev), poseBlock(kf)}});
  std::vector<MatX> J_blocks;
  const VecX r_post = evaluateTangent(term, &J_blocks);
  std::vector<double*> wanted;
  int n = 0;
  for (std::size_t i = 0; i < term.blocks.size(); ++i) {
    if (term.blocks[i].tangentSize() == 0) continue;
    wanted.push_back(term.blocks[i].x);
    n += term.blocks[i].tangentSize();
  }
  MatX J(r_post.size(), n);
  for (int i = 0, col = 0; i < static_cast<int>(J_blocks.size()); col += static_cast<int>(J_blocks[i].cols()), ++i)
    J.middleCols(col, J_blocks[i].cols()) = J_blocks[i];
  // The factor is whitened (R = I) and weighted by its loss (w = rho'). C:
  // the covariance of its blocks in the window without it; the residual it
  // would have had there is (I + w J C J^T) r_post (linear case).
  double rho[3] = {r_post.squaredNorm(), 1.0, 0.0};
  if (odometry_loss_) odometry_loss_->Evaluate(r_post.squaredNorm(), rho);
  const double w = rho[1];
  std::vector<ResidualTerm> without = terms();
  // The only term on exactly (previous pose, its xi, newest pose).
  without.erase(std::remove_if(without.begin(), without.end(),
                               [&](const ResidualTerm& t) {
                                 return t.blocks.size() == 3 && t.blocks[0].x == prev.pose &&
                                        t.blocks[2].x == kf.pose;
                               }),
                without.end());
  const MatX C = marginalCovariance(without, wanted);
  const MatX JCJt = J * C * J.transpose();
  const VecX r_pre = r_post + w * JCJt * r_post;
  const MatX S = MatX::Identity(r_post.size(), r_post.size()) + JCJt;
  const double d2 = r_pre.dot(S.ldlt().solve(r_pre));
  return std::isfinite(d2) ? d2 : r_post.squaredNorm();
}

bool SlidingWindow::releaseXiWalk(std::size_t intervals_back, const Vec5& release_sigma) {
  if (intervals_back + 1 >= keyframes_.size()) return false;
  const std::size_t k = keyframes_.size() - 1 - intervals_back;
  WindowKeyframe& kf = *keyframes_[k];
  if (!kf.xi_walk) return false;
  kf.xi_walk = std::make_unique<XiRandomWalkFactor>(options_.sigma_xi_rw, toSeconds(kf.t_ns - keyframes_[k - 1]->t_ns),
                                                    release_sigma);
  return true;
}

void SlidingWindow::rejectNewestOdometry() {
  WindowKeyframe& kf = *keyframes_.back();
  if (!kf.odometry) return;
  kf.odometry.reset();
  kf.odometry_compensation.reset();
  kf.odometry_rejected = true;
  copyValues(values_before_solve_, false);
}

int SlidingWindow::restoreRejectedOdometry(std::size_t intervals) {
  int restored = 0;
  for (std::size_t back = 0; back < intervals && back + 1 < keyframes_.size(); ++back) {
    const std::size_t k = keyframes_.size() - 1 - back;
    WindowKeyframe& kf = *keyframes_[k];
    if (!kf.odometry_rejected) continue;
    makeOdometryFactor(*keyframes_[k - 1], kf);
    kf.odometry_rejected = false;
    restored += kf.odometry ? 1 : 0;
  }
  return restored;
}

void SlidingWindow::marginalizeOldest() {
  if (keyframes_.size() < 2) return;
  fej_terms_.clear();
  WindowKeyframe& old = *keyframes_.front();
  std::vector<ResidualTerm> terms;
  if (prior_) terms.push_back(prior_->term());
  appendKeyframeTerms(0, terms);
  appendKeyframeTerms(1, terms);
  // Keyframe 1's own factors (manifold, zero velocity) do not touch the old one.
  WindowKeyframe& next = *keyframes_[1];
  terms.erase(std::remove_if(terms.begin(), terms.end(),
                             [&](const ResidualTerm& t) {
                               for (const ParameterBlock& b : t.blocks)
                                 if (b.x == old.pose || b.x == old.speed_bias || b.x == old.xi || b.x == old.m)
                                   return false;
                               return true;
                             }),
              terms.end());
  std::vector<double*> marginalized = {old.pose, old.speed_bias};
  if (options_.mode == KinematicsMode::kXi) marginalized.push_back(old.xi);
  if (old.manifold) marginalized.push_back(old.m);
  std::vector<std::int64_t> hosted;
  for (auto& [id, lm] : landmarks_) {
    if (lm->host != &old) continue;
    hosted.push_back(id);
    marginalized.push_back(landmarkBlock(*lm).x);
    appendLandmarkTerms(*lm, terms);
  }
  // Blocks of the list that no term touches (e.g. an unobserved block) cannot be marginalized.
  marginalized.erase(std::remove_if(marginalized.begin(), marginalized.end(),
                                    [&](double* x) {
                                      for (const ResidualTerm& t : terms)
                                        for (const ParameterBlock& b : t.blocks)
                                          if (b.x == x) return false;
                                      return true;
                                    }),
                     marginalized.end());
  std::unique_ptr<LinearPrior> prior = marginalize(terms, marginalized, prior_.get(), options_.ba.prior_fej);

  // A hosted landmark goes with its host; the feature's later observations
  // (after the newest keyframe) start a new track.
  for (std::int64_t id : hosted) eraseLandmark(landmarks_.find(id));
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    std::vector<WindowKeyframe*>& track = it->second;
    track.erase(std::remove(track.begin(), track.end(), &old), track.end());
    it = track.empty() ? tracks_.erase(it) : std::next(it);
  }
  next.imu.reset();
  next.odometry.reset();
  next.odometry_compensation.reset();
  next.xi_walk.reset();
  next.m_walk.reset();
  prior_ = std::move(prior);
  keyframes_.pop_front();
}

void SlidingWindow::newestCovariance(Mat6* P_pose, Mat5* P_xi, double* var_time_offset) const {
  fej_terms_.clear();
  WindowKeyframe& kf = *keyframes_.back();
  const ParameterBlock xi = xiBlock(kf);
  std::vector<double*> wanted = {kf.pose};
  if (xi.tangentSize() > 0) wanted.push_back(xi.x);
  const bool with_time_offset = var_time_offset && options_.camera_time_offset.estimate;
  if (with_time_offset) wanted.push_back(const_cast<double*>(time_offset_));
  const MatX C = marginalCovariance(terms(), wanted);
  if (var_time_offset) *var_time_offset = with_time_offset ? C(C.rows() - 1, C.cols() - 1) : 0.0;
  *P_pose = C.topLeftCorner<6, 6>();
  P_xi->setZero();
  if (options_.mode == KinematicsMode::kXi) {
    *P_xi = C.block<5, 5>(6, 6);
  } else if (options_.mode == KinematicsMode::kOrdinaryB) {
    const Vec5 d = XiDirectionManifold::direction();
    *P_xi = d * C(6, 6) * d.transpose();
  }
}

}  // namespace skidvio::ba
