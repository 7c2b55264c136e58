#include "filter/state.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace skidvio {
namespace {

// Copies the lower triangle onto the upper one: P is symmetric by construction.
void mirrorLowerToUpper(MatX& P) {
  const Eigen::Index n = P.rows();
  for (Eigen::Index j = 1; j < n; ++j) {
    P.col(j).head(j) = P.row(j).head(j).transpose();
  }
}

void requirePrior(const MatX& P, const char* name) {
  const bool finite = P.allFinite();
  const bool symmetric = finite && (P - P.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * P.cwiseAbs().maxCoeff();
  const bool positive = finite && (P.diagonal().array() > 0.0).all();
  if (!finite || !symmetric || !positive) {
    throw std::invalid_argument(std::string("State: prior covariance ") + name +
                                " must be finite, symmetric, with a positive diagonal");
  }
}

const char* problemName(CovarianceProblem p) {
  switch (p) {
    case CovarianceProblem::kNone: return "healthy";
    case CovarianceProblem::kNonFinite: return "non-finite entry";
    case CovarianceProblem::kNonPositiveDiagonal: return "non-positive diagonal";
    case CovarianceProblem::kAsymmetric: return "asymmetric";
    case CovarianceProblem::kCorrelationAboveOne: return "correlation above one";
    case CovarianceProblem::kNotPositiveDefinite: return "not positive definite (Cholesky failed)";
  }
  return "unknown";
}

CovarianceHealth checkDiagonal(const MatX& P) {
  for (int i = 0; i < P.rows(); ++i) {
    const double d = P(i, i);
    if (!std::isfinite(d)) return {CovarianceProblem::kNonFinite, i, i, d};
    if (d <= 0.0) return {CovarianceProblem::kNonPositiveDiagonal, i, i, d};
  }
  return {};
}

}  // namespace

std::string CovarianceHealth::describe() const {
  if (ok()) return "covariance healthy";
  std::ostringstream s;
  s << "covariance " << problemName(problem);
  if (row >= 0) s << " at (" << row << ", " << col << "), value " << value;
  return s.str();
}

State::State(const StateInit& init)
    : t_ns_(init.t_ns),
      imu_(init.imu),
      imu_fej_(init.imu),
      xi_(init.xi),
      xi_fej_(init.xi),
      use_manifold_(init.use_manifold),
      m_(init.m),
      m_fej_(init.m),
      use_camera_time_offset_(init.use_camera_time_offset),
      t_d_(init.use_camera_time_offset ? init.camera_time_offset_s : 0.0) {
  requirePrior(init.P_imu, "P_imu");
  requirePrior(init.P_xi, "P_xi");
  if (use_manifold_) requirePrior(init.P_m, "P_m");
  if (use_camera_time_offset_) requirePrior(MatX::Constant(1, 1, init.P_camera_time_offset), "P_camera_time_offset");
  if (!std::isfinite(t_d_)) throw std::invalid_argument("State: the camera time offset must be finite");
  const int n = StateLayout::kImuDim + StateLayout::kXiDim + (use_manifold_ ? StateLayout::kManifoldDim : 0) +
                (use_camera_time_offset_ ? StateLayout::kCameraTimeOffsetDim : 0);
  P_ = MatX::Zero(n, n);
  P_.block<StateLayout::kImuDim, StateLayout::kImuDim>(StateLayout::kImuOffset, StateLayout::kImuOffset) =
      init.P_imu;
  P_.block<StateLayout::kXiDim, StateLayout::kXiDim>(StateLayout::kXiOffset, StateLayout::kXiOffset) = init.P_xi;
  if (use_manifold_) {
    P_.block<StateLayout::kManifoldDim, StateLayout::kManifoldDim>(StateLayout::kManifoldOffset,
                                                                   StateLayout::kManifoldOffset) = init.P_m;
  }
  if (use_camera_time_offset_) P_(n - 1, n - 1) = init.P_camera_time_offset;
  mirrorLowerToUpper(P_);
}

StateBlock State::manifoldBlock() const {
  if (!use_manifold_) throw std::invalid_argument("State: the ground manifold is disabled");
  return {StateLayout::kManifoldOffset, StateLayout::kManifoldDim};
}

StateBlock State::cameraTimeOffsetBlock() const {
  if (!use_camera_time_offset_) throw std::invalid_argument("State: the camera time offset is not estimated");
  return {StateLayout::kManifoldOffset + (use_manifold_ ? StateLayout::kManifoldDim : 0),
          StateLayout::kCameraTimeOffsetDim};
}

const Vec6& State::manifold() const {
  if (!use_manifold_) throw std::invalid_argument("State: the ground manifold is disabled");
  return m_;
}

const Vec6& State::manifoldFej() const {
  if (!use_manifold_) throw std::invalid_argument("State: the ground manifold is disabled");
  return m_fej_;
}

const Clone& State::clone(TimeNs t_ns) const {
  const auto it = clones_.find(t_ns);
  if (it == clones_.end()) throw std::invalid_argument("State: no clone at t_ns = " + std::to_string(t_ns));
  return it->second;
}

MatX State::covarianceOf(const std::vector<StateBlock>& blocks) const {
  checkBlocks(blocks, -1);
  int n = 0;
  for (const StateBlock& b : blocks) n += b.size;
  MatX C(n, n);
  int row = 0;
  for (const StateBlock& bi : blocks) {
    int col = 0;
    for (const StateBlock& bj : blocks) {
      C.block(row, col, bi.size, bj.size) = P_.block(bi.offset, bj.offset, bi.size, bj.size);
      col += bj.size;
    }
    row += bi.size;
  }
  return C;
}

void State::checkBlocks(const std::vector<StateBlock>& blocks, int h_cols) const {
  int total = 0;
  for (const StateBlock& b : blocks) {
    if (b.size <= 0 || b.offset < 0 || b.offset + b.size > dim()) {
      throw std::invalid_argument("State: block [" + std::to_string(b.offset) + ", +" + std::to_string(b.size) +
                                  ") outside the state of dimension " + std::to_string(dim()));
    }
    total += b.size;
  }
  if (h_cols >= 0 && total != h_cols) {
    throw std::invalid_argument("State: H has " + std::to_string(h_cols) + " columns but the blocks cover " +
                                std::to_string(total));
  }
}

MatX State::projectCovariance(const MatX& H, const std::vector<StateBlock>& blocks) const {
  checkBlocks(blocks, static_cast<int>(H.cols()));
  MatX HPHt = MatX::Zero(H.rows(), H.rows());
  int ci = 0;
  for (const StateBlock& bi : blocks) {
    int cj = 0;
    for (const StateBlock& bj : blocks) {
      HPHt.noalias() += H.middleCols(ci, bi.size) * P_.block(bi.offset, bj.offset, bi.size, bj.size) *
                        H.middleCols(cj, bj.size).transpose();
      cj += bj.size;
    }
    ci += bi.size;
  }
  return 0.5 * (HPHt + HPHt.transpose());
}

CovarianceHealth State::checkHealth(HealthCheckLevel level) const {
  CovarianceHealth h = checkDiagonal(P_);
  if (!h.ok() || level == HealthCheckLevel::kDiagonal) return h;
  const int n = dim();
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double v = P_(i, j);
      if (!std::isfinite(v)) return {CovarianceProblem::kNonFinite, i, j, v};
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = j + 1; i < n; ++i) {
      const double scale = std::sqrt(P_(i, i) * P_(j, j));
      if (std::abs(P_(i, j) - P_(j, i)) > 1e-9 * scale) return {CovarianceProblem::kAsymmetric, i, j, P_(i, j)};
      if (std::abs(P_(i, j)) > (1.0 + 1e-9) * scale) {
        return {CovarianceProblem::kCorrelationAboveOne, i, j, P_(i, j) / scale};
      }
    }
  }
  if (Eigen::LLT<MatX>(P_).info() != Eigen::Success) return {CovarianceProblem::kNotPositiveDefinite, -1, -1, 0.0};
  return {};
}

void State::applyImuPropagation(TimeNs t_ns, const ImuState& imu_propagated, const Mat15& Phi,
                                const Mat15& Qd_imu, const Vec5& Qd_xi_diag) {
  if (t_ns < t_ns_) throw std::invalid_argument("State: propagation backwards in time");
  constexpr int kI = StateLayout::kImuDim;
  const int n_rest = dim() - kI;
  const Mat15 P_II = P_.topLeftCorner<kI, kI>();
  Mat15 P_II_new = Phi * P_II * Phi.transpose() + Qd_imu;
  P_.topLeftCorner<kI, kI>() = 0.5 * (P_II_new + P_II_new.transpose());
  if (n_rest > 0) {
    const MatX P_I_rest = Phi * P_.topRightCorner(kI, n_rest);
    P_.topRightCorner(kI, n_rest) = P_I_rest;
    P_.bottomLeftCorner(n_rest, kI) = P_I_rest.transpose();
  }
  P_.diagonal().segment<StateLayout::kXiDim>(StateLayout::kXiOffset) += Qd_xi_diag;
  imu_ = imu_propagated;
  imu_fej_ = imu_propagated;
  t_ns_ = t_ns;
}

TimeNs State::augmentClone(const Vec6& d_capture_d_time_offset) {
  if (hasClone(t_ns_)) {
    throw std::invalid_argument("State: a clone at t_ns = " + std::to_string(t_ns_) + " exists already");
  }
  const bool with_t_d = !d_capture_d_time_offset.isZero(0.0);
  if (with_t_d && (!use_camera_time_offset_ || !d_capture_d_time_offset.allFinite())) {
    throw std::invalid_argument("State::augmentClone: a finite time-offset Jacobian needs the t_d block");
  }
  constexpr int kC = StateLayout::kCloneDim;
  const int n = dim();
  MatX P_new(n + kC, n + kC);
  P_new.topLeftCorner(n, n) = P_;
  // The clone's error equals the IMU pose error: d_clone_d_x = [I_6 0 ...];
  // a camera clone with t_d adds J dt_d: d_clone_d_x = [I_6 0 .. J ..].
  MatX rows = P_.middleRows<kC>(imuPoseBlock().offset);
  if (with_t_d) rows.noalias() += d_capture_d_time_offset * P_.row(cameraTimeOffsetBlock().offset);
  P_new.block(n, 0, kC, n) = rows;
  P_new.block(0, n, n, kC) = rows.transpose();
  Mat6 P_cc = rows.middleCols<kC>(imuPoseBlock().offset);
  if (with_t_d) P_cc += rows.col(cameraTimeOffsetBlock().offset) * d_capture_d_time_offset.transpose();
  P_new.block<kC, kC>(n, n) = 0.5 * (P_cc + P_cc.transpose());
  P_.swap(P_new);
  Clone c;
  c.T_G_I = imu_.pose();
  c.T_G_I_fej = imu_.pose();
  c.offset = n;
  c.d_capture_d_time_offset = d_capture_d_time_offset;
  clones_.emplace(t_ns_, c);
  return t_ns_;
}

void State::marginalizeClone(TimeNs t_ns) {
  const int o = clone(t_ns).offset;
  constexpr int kC = StateLayout::kCloneDim;
  const int n = dim();
  const int tail = n - o - kC;
  MatX P_new(n - kC, n - kC);
  P_new.topLeftCorner(o, o) = P_.topLeftCorner(o, o);
  P_new.topRightCorner(o, tail) = P_.topRightCorner(o, tail);
  P_new.bottomLeftCorner(tail, o) = P_.bottomLeftCorner(tail, o);
  P_new.bottomRightCorner(tail, tail) = P_.bottomRightCorner(tail, tail);
  P_.swap(P_new);
  clones_.erase(t_ns);
  for (auto& kv : clones_) {
    if (kv.second.offset > o) kv.second.offset -= kC;
  }
}

UpdateResult State::update(const MatX& H, const std::vector<StateBlock>& blocks, const VecX& r, const MatX& R) {
  checkBlocks(blocks, static_cast<int>(H.cols()));
  const Eigen::Index m = r.size();
  if (H.rows() != m || R.rows() != m || R.cols() != m) {
    throw std::invalid_argument("State::update: H is " + std::to_string(H.rows()) + " rows, r " +
                                std::to_string(m) + ", R " + std::to_string(R.rows()) + "x" +
                                std::to_string(R.cols()));
  }
  UpdateResult result;
  result.dof = static_cast<int>(m);
  if (m == 0) return result;
  if (!H.allFinite() || !r.allFinite() || !R.allFinite()) {
    result.status = UpdateStatus::kNonFiniteInput;
    return result;
  }

  // P H^T (n x m), touching only the columns of P that H involves.
  MatX PHt = MatX::Zero(dim(), m);
  int col = 0;
  for (const StateBlock& b : blocks) {
    PHt.noalias() += P_.middleCols(b.offset, b.size) * H.middleCols(col, b.size).transpose();
    col += b.size;
  }
  // S = H P H^T + R, symmetrized.
  MatX S = R;
  col = 0;
  for (const StateBlock& b : blocks) {
    S.noalias() += H.middleCols(col, b.size) * PHt.middleRows(b.offset, b.size);
    col += b.size;
  }
  S = 0.5 * (S + S.transpose()).eval();
  const Eigen::LLT<MatX> llt(S);
  if (llt.info() != Eigen::Success) {
    result.status = UpdateStatus::kInnovationNotPositiveDefinite;
    return result;
  }
  // W^T = L^-1 (P H^T)^T, so K = W L^-1 and K S K^T = W W^T.
  const MatX Wt = llt.matrixL().solve(PHt.transpose());
  const VecX Linv_r = llt.matrixL().solve(r);
  result.mahalanobis_sq = Linv_r.squaredNorm();
  const VecX dx = Wt.transpose() * Linv_r;

  P_.selfadjointView<Eigen::Lower>().rankUpdate(Wt.transpose(), -1.0);
  result.health = checkDiagonal(P_);
  if (!result.health.ok()) {
    // Undo: a reset of the whole filter would cost more than losing this
    // measurement (docs/filter_state.md "Health").
    P_.selfadjointView<Eigen::Lower>().rankUpdate(Wt.transpose(), 1.0);
    mirrorLowerToUpper(P_);
    result.status = UpdateStatus::kCovarianceUnhealthy;
    return result;
  }
  mirrorLowerToUpper(P_);
  boxplusInPlace(dx);
  return result;
}

UpdateResult State::update(const MatX& H_full, const VecX& r, const MatX& R) {
  return update(H_full, {StateBlock{0, dim()}}, r, R);
}

UpdateResult State::updateInformation(const MatX& Lambda, const VecX& g, const std::vector<StateBlock>& blocks,
                                      InformationUpdateScratch* scratch) {
  checkBlocks(blocks, static_cast<int>(Lambda.cols()));
  const Eigen::Index d = Lambda.cols();
  if (Lambda.rows() != d || g.size() != d) {
    throw std::invalid_argument("State::updateInformation: Lambda is " + std::to_string(Lambda.rows()) + "x" +
                                std::to_string(d) + ", g " + std::to_string(g.size()));
  }
  UpdateResult result;
  if (d == 0) return result;
  if (!Lambda.allFinite() || !g.allFinite()) {
    result.status = UpdateStatus::kNonFiniteInput;
    return result;
  }
  InformationUpdateScratch local;
  InformationUpdateScratch& w = scratch != nullptr ? *scratch : local;
  // P_xc = P(:, blocks): only the involved columns (a copy: P is overwritten below).
  w.P_xc.resize(dim(), d);
  int col = 0;
  for (const StateBlock& b : blocks) {
    w.P_xc.middleCols(col, b.size) = P_.middleCols(b.offset, b.size);
    col += b.size;
  }
  // K H = P_xc A^-1 Lambda and K r = P_xc A^-1 g with A = I + Lambda P_cc,
  // P_cc = P(blocks, blocks) read from the rows of P_xc. A is similar to
  // I + P_cc^1/2 Lambda P_cc^1/2, so its eigenvalues are >= 1: it is invertible
  // whatever the rank of Lambda or P_cc (no Cholesky of P_cc needed).
  w.A.setIdentity(d, d);
  col = 0;
  for (const StateBlock& b : blocks) {
    w.A.noalias() += Lambda.middleCols(col, b.size) * w.P_xc.middleRows(b.offset, b.size);
    col += b.size;
  }
  const Eigen::PartialPivLU<Eigen::Ref<MatX>> lu(w.A);  // factorizes A in place
  w.G = lu.solve(Lambda);
  const VecX v = lu.solve(g);
  if (!w.G.allFinite() || !v.allFinite()) {
    result.status = UpdateStatus::kInnovationNotPositiveDefinite;
    return result;
  }
  const VecX dx = w.P_xc * v;
  w.X.resize(dim(), d);
  w.X.noalias() = w.P_xc * w.G;
  // P_xc A^-1 Lambda P_xc^T is symmetric in exact arithmetic: one triangle, mirrored.
  P_.triangularView<Eigen::Lower>() -= w.X * w.P_xc.transpose();
  result.health = checkDiagonal(P_);
  if (!result.health.ok()) {
    P_.triangularView<Eigen::Lower>() += w.X * w.P_xc.transpose();  // undo, as in update
    mirrorLowerToUpper(P_);
    result.status = UpdateStatus::kCovarianceUnhealthy;
    return result;
  }
  mirrorLowerToUpper(P_);
  boxplusInPlace(dx);
  return result;
}

void State::resetVelocity(const Vec3& v_G_I, double variance) {
  if (!v_G_I.allFinite() || !std::isfinite(variance) || variance <= 0.0)
    throw std::invalid_argument("State::resetVelocity: the velocity must be finite and the variance positive");
  imu_.v_G_I = v_G_I;
  imu_fej_.v_G_I = v_G_I;
  const int v = StateLayout::kImuOffset + ImuErr::kVel;
  P_.middleRows<3>(v).setZero();
  P_.middleCols<3>(v).setZero();
  P_.block<3, 3>(v, v) = Mat3::Identity() * variance;
}

void State::boxplusInPlace(const VecX& dx) {
  if (dx.size() != dim()) {
    throw std::invalid_argument("State::boxplus: dx has size " + std::to_string(dx.size()) + ", state " +
                                std::to_string(dim()));
  }
  imu_ = skidvio::boxplus(imu_, Vec15(dx.segment<StateLayout::kImuDim>(StateLayout::kImuOffset)));
  xi_ += dx.segment<StateLayout::kXiDim>(StateLayout::kXiOffset);
  if (use_manifold_) m_ += dx.segment<StateLayout::kManifoldDim>(StateLayout::kManifoldOffset);
  if (use_camera_time_offset_) t_d_ += dx(cameraTimeOffsetBlock().offset);
  for (auto& kv : clones_) {
    Clone& c = kv.second;
    c.T_G_I = skidvio::boxplus(c.T_G_I, Vec6(dx.segment<StateLayout::kCloneDim>(c.offset)));
  }
}

void State::addProcessNoise(const StateBlock& block, const VecX& variance) {
  checkBlocks({block}, block.size);
  if (variance.size() != block.size || !variance.allFinite() || (variance.array() < 0.0).any())
    throw std::invalid_argument("State::addProcessNoise: variance must have the block's size, finite and >= 0");
  P_.diagonal().segment(block.offset, block.size) += variance;
}

void State::transformBlock6(int offset, const Mat6& A) {
  static_assert(StateLayout::kManifoldDim == 6 && StateLayout::kCloneDim == 6, "6-wide blocks");
  // Into kept storage: every clone is re-linearized at every update, at the same dim().
  transform_rows_.noalias() = A * P_.middleRows<6>(offset);  // A P(b, :)
  P_.middleRows<6>(offset) = transform_rows_;
  transform_cols_.noalias() = P_.middleCols<6>(offset) * A.transpose();  // (A P)(:, b) A^T
  P_.middleCols<6>(offset) = transform_cols_;
  const Mat6 P_bb = P_.block<6, 6>(offset, offset);
  P_.block<6, 6>(offset, offset) = 0.5 * (P_bb + P_bb.transpose());
}

void State::reparameterizeManifold(const Mat6& d_new_d_old, const Vec6& m_new) {
  transformBlock6(manifoldBlock().offset, d_new_d_old);
  m_ = m_new;
  m_fej_ = m_new;
}

void State::resetCloneFirstEstimate(TimeNs t_ns, const Mat6& d_new_d_old) {
  auto it = clones_.find(t_ns);
  if (it == clones_.end()) {
    throw std::invalid_argument("State::resetCloneFirstEstimate: no clone at t_ns = " + std::to_string(t_ns));
  }
  transformBlock6(it->second.offset, d_new_d_old);
  it->second.T_G_I_fej = it->second.T_G_I;
}

State boxplus(const State& x, const VecX& dx) {
  State out = x;
  out.boxplusInPlace(dx);
  return out;
}

VecX boxminus(const State& x1, const State& x0) {
  if (x1.dim() != x0.dim() || x1.hasManifold() != x0.hasManifold() ||
      x1.hasCameraTimeOffset() != x0.hasCameraTimeOffset() || x1.clones().size() != x0.clones().size()) {
    throw std::invalid_argument("boxminus(State): the two states have different layouts");
  }
  VecX d(x0.dim());
  d.segment<StateLayout::kImuDim>(StateLayout::kImuOffset) = boxminus(x1.imu(), x0.imu());
  d.segment<StateLayout::kXiDim>(StateLayout::kXiOffset) = x1.xi() - x0.xi();
  if (x0.hasManifold()) {
    d.segment<StateLayout::kManifoldDim>(StateLayout::kManifoldOffset) = x1.manifold() - x0.manifold();
  }
  if (x0.hasCameraTimeOffset()) d(x0.cameraTimeOffsetBlock().offset) = x1.cameraTimeOffset() - x0.cameraTimeOffset();
  auto it1 = x1.clones().begin();
  for (const auto& kv : x0.clones()) {
    if (it1->first != kv.first || it1->second.offset != kv.second.offset) {
      throw std::invalid_argument("boxminus(State): the two states have different clones");
    }
    d.segment<StateLayout::kCloneDim>(kv.second.offset) = boxminus(it1->second.T_G_I, kv.second.T_G_I);
    ++it1;
  }
  return d;
}

}  // namespace skidvio
