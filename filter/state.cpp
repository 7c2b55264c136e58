#include "filter/state.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "core/pivoted_cholesky.h"

namespace skidvio {
namespace {

// Copies the lower triangle onto the upper one: P is symmetric by construction.
void mirrorLowerToUpper(Eigen::Ref<MatX> P) {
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

CovarianceHealth checkDiagonal(const Eigen::Ref<const MatX>& P) {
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

std::string UpdateResult::describe() const {
  std::ostringstream s;
  switch (status) {
    case UpdateStatus::kOk: s << "applied"; break;
    case UpdateStatus::kNonFiniteInput: s << "non-finite Jacobian, residual or noise"; break;
    case UpdateStatus::kInnovationNotPositiveDefinite: s << "innovation covariance not positive definite"; break;
    case UpdateStatus::kCovarianceUnhealthy: s << "it would leave the " << health.describe(); break;
  }
  s << " (" << dof << " rows)";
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
      t_d_(init.use_camera_time_offset ? init.camera_time_offset_s : 0.0),
      use_ground_offset_(init.use_ground_offset),
      z_O_ground_(init.use_ground_offset ? init.ground_offset_m : 0.0) {
  requirePrior(init.P_imu, "P_imu");
  requirePrior(init.P_xi, "P_xi");
  if (use_manifold_) requirePrior(init.P_m, "P_m");
  if (use_camera_time_offset_) requirePrior(MatX::Constant(1, 1, init.P_camera_time_offset), "P_camera_time_offset");
  if (!std::isfinite(t_d_)) throw std::invalid_argument("State: the camera time offset must be finite");
  if (use_ground_offset_) requirePrior(MatX::Constant(1, 1, init.P_ground_offset), "P_ground_offset");
  if (!std::isfinite(z_O_ground_)) throw std::invalid_argument("State: the ground offset must be finite");
  const int n = StateLayout::kImuDim + StateLayout::kXiDim + (use_manifold_ ? StateLayout::kManifoldDim : 0) +
                (use_camera_time_offset_ ? StateLayout::kCameraTimeOffsetDim : 0) +
                (use_ground_offset_ ? StateLayout::kGroundOffsetDim : 0);
  if (init.reserve_clones < 0) throw std::invalid_argument("State: reserve_clones must be >= 0");
  const int n_max = n + init.reserve_clones * StateLayout::kCloneDim;
  P_storage_.resize(static_cast<Eigen::Index>(n_max) * n_max);
  dim_ = n;
  auto P = this->P();
  P.setZero();
  P.block<StateLayout::kImuDim, StateLayout::kImuDim>(StateLayout::kImuOffset, StateLayout::kImuOffset) =
      init.P_imu;
  P.block<StateLayout::kXiDim, StateLayout::kXiDim>(StateLayout::kXiOffset, StateLayout::kXiOffset) = init.P_xi;
  if (use_manifold_) {
    P.block<StateLayout::kManifoldDim, StateLayout::kManifoldDim>(StateLayout::kManifoldOffset,
                                                                   StateLayout::kManifoldOffset) = init.P_m;
  }
  if (use_camera_time_offset_) {
    const int i = cameraTimeOffsetBlock().offset;
    P(i, i) = init.P_camera_time_offset;
  }
  if (use_ground_offset_) {
    const int i = groundOffsetBlock().offset;
    P(i, i) = init.P_ground_offset;
  }
  mirrorLowerToUpper(P);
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

StateBlock State::groundOffsetBlock() const {
  if (!use_ground_offset_) throw std::invalid_argument("State: the ground offset is not estimated");
  return {StateLayout::kManifoldOffset + (use_manifold_ ? StateLayout::kManifoldDim : 0) +
              (use_camera_time_offset_ ? StateLayout::kCameraTimeOffsetDim : 0),
          StateLayout::kGroundOffsetDim};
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
      C.block(row, col, bi.size, bj.size) = P().block(bi.offset, bj.offset, bi.size, bj.size);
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
  MatX HPHt;
  projectCovariance(H, blocks, HPHt);
  return HPHt;
}

void State::projectCovariance(const MatX& H, const std::vector<StateBlock>& blocks, MatX& out) const {
  checkBlocks(blocks, static_cast<int>(H.cols()));
  const auto P = this->P();
  auto HPHt = work_.HPHt.view(H.rows(), H.rows());
  HPHt.setZero();
  int ci = 0;
  for (const StateBlock& bi : blocks) {
    int cj = 0;
    for (const StateBlock& bj : blocks) {
      // (H_i P_ij) H_j^T, the product Eigen would form for the chain, in kept storage.
      auto HP = work_.HP.view(H.rows(), bj.size);
      HP.noalias() = H.middleCols(ci, bi.size) * P.block(bi.offset, bj.offset, bi.size, bj.size);
      HPHt.noalias() += HP * H.middleCols(cj, bj.size).transpose();
      cj += bj.size;
    }
    ci += bi.size;
  }
  out.resize(H.rows(), H.rows());
  out = 0.5 * (HPHt + HPHt.transpose());
}

CovarianceHealth State::checkHealth(HealthCheckLevel level) const {
  CovarianceHealth h = checkDiagonal(P());
  if (!h.ok() || level == HealthCheckLevel::kDiagonal) return h;
  const int n = dim();
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double v = P()(i, j);
      if (!std::isfinite(v)) return {CovarianceProblem::kNonFinite, i, j, v};
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = j + 1; i < n; ++i) {
      const double scale = std::sqrt(P()(i, i) * P()(j, j));
      if (std::abs(P()(i, j) - P()(j, i)) > 1e-9 * scale) return {CovarianceProblem::kAsymmetric, i, j, P()(i, j)};
      if (std::abs(P()(i, j)) > (1.0 + 1e-9) * scale) {
        return {CovarianceProblem::kCorrelationAboveOne, i, j, P()(i, j) / scale};
      }
    }
  }
  if (Eigen::LLT<MatX>(P()).info() != Eigen::Success) return {CovarianceProblem::kNotPositiveDefinite, -1, -1, 0.0};
  return {};
}

void State::applyImuPropagation(TimeNs t_ns, const ImuState& imu_propagated, const Mat15& Phi,
                                const Mat15& Qd_imu, const Vec5& Qd_xi_diag) {
  if (t_ns < t_ns_) throw std::invalid_argument("State: propagation backwards in time");
  constexpr int kI = StateLayout::kImuDim;
  const int n_rest = dim() - kI;
  auto P = this->P();
  const Mat15 P_II = P.topLeftCorner<kI, kI>();
  Mat15 P_II_new = Phi * P_II * Phi.transpose() + Qd_imu;
  P.topLeftCorner<kI, kI>() = 0.5 * (P_II_new + P_II_new.transpose());
  if (n_rest > 0) {
    auto P_I_rest = work_.imu_rest.view(kI, n_rest);
    P_I_rest.noalias() = Phi * P.topRightCorner(kI, n_rest);
    P.topRightCorner(kI, n_rest) = P_I_rest;
    P.bottomLeftCorner(n_rest, kI) = P_I_rest.transpose();
  }
  P.diagonal().segment<StateLayout::kXiDim>(StateLayout::kXiOffset) += Qd_xi_diag;
  imu_ = imu_propagated;
  imu_fej_ = imu_propagated;
  t_ns_ = t_ns;
}

void State::resizeCovariance(int n) {
  const int n_old = dim_;
  const Eigen::Index needed = static_cast<Eigen::Index>(n) * n;
  if (P_storage_.size() < needed) {
    // Past the reserved size (StateInit::reserve_clones): grow once to this size.
    VecX bigger(needed);
    Eigen::Map<MatX, Eigen::AlignedMax>(bigger.data(), n_old, n_old) = P();
    P_storage_.swap(bigger);
  }
  double* data = P_storage_.data();
  const int keep = std::min(n_old, n);
  // Column j moves from j * n_old to j * n. Growing, the columns move up:
  // the last first; shrinking, down: the first first. memmove: a column's
  // old and new places may overlap.
  if (n > n_old) {
    for (int j = keep - 1; j > 0; --j)
      std::memmove(data + static_cast<std::ptrdiff_t>(j) * n, data + static_cast<std::ptrdiff_t>(j) * n_old,
                   sizeof(double) * keep);
  } else {
    for (int j = 1; j < keep; ++j)
      std::memmove(data + static_cast<std::ptrdiff_t>(j) * n, data + static_cast<std::ptrdiff_t>(j) * n_old,
                   sizeof(double) * keep);
  }
  dim_ = n;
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
  // The clone's error equals the IMU pose error: d_clone_d_x = [I_6 0 ...];
  // a camera clone with t_d adds J dt_d: d_clone_d_x = [I_6 0 .. J ..].
  // Its rows are taken before P is re-laid out at the larger size.
  auto rows = work_.clone_rows.view(kC, n);
  rows = P().middleRows<kC>(imuPoseBlock().offset);
  if (with_t_d) rows.noalias() += d_capture_d_time_offset * P().row(cameraTimeOffsetBlock().offset);
  Mat6 P_cc = rows.middleCols<kC>(imuPoseBlock().offset);
  if (with_t_d) {
    // Fixed-size operands: a product with the view's dynamic column would go through a heap temporary.
    const Vec6 P_c_td = rows.col(cameraTimeOffsetBlock().offset);
    P_cc += P_c_td * d_capture_d_time_offset.transpose();
  }
  resizeCovariance(n + kC);
  auto P = this->P();
  P.block(n, 0, kC, n) = rows;
  P.block(0, n, n, kC) = rows.transpose();
  P.block<kC, kC>(n, n) = 0.5 * (P_cc + P_cc.transpose());
  Clone c;
  c.T_G_I = imu_.pose();
  c.T_G_I_fej = imu_.pose();
  c.offset = n;
  c.d_capture_d_time_offset = d_capture_d_time_offset;
  std::map<TimeNs, Clone>::node_type& node = spare_clone_node_.node;
  if (node.empty()) {
    clones_.emplace(t_ns_, c);
  } else {
    // The node of the last marginalized clone: no allocation in a full window.
    node.key() = t_ns_;
    node.mapped() = c;
    clones_.insert(std::move(node));
    node = {};
  }
  return t_ns_;
}

void State::marginalizeClone(TimeNs t_ns) {
  const int o = clone(t_ns).offset;
  constexpr int kC = StateLayout::kCloneDim;
  const int n = dim();
  // Move the rows and columns after the clone's over it, then drop the last kC.
  auto P = this->P();
  for (int j = 0; j < n; ++j) {
    for (int i = o; i + kC < n; ++i) P(i, j) = P(i + kC, j);
  }
  for (int j = o; j + kC < n; ++j) P.col(j).head(n - kC) = P.col(j + kC).head(n - kC);
  resizeCovariance(n - kC);
  spare_clone_node_.node = clones_.extract(t_ns);  // kept for the next augmentClone
  for (auto& kv : clones_) {
    if (kv.second.offset > o) kv.second.offset -= kC;
  }
}

UpdateResult State::update(const Eigen::Ref<const MatX>& H, const std::vector<StateBlock>& blocks,
                          const Eigen::Ref<const VecX>& r, const Eigen::Ref<const MatX>& R) {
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
  auto P = this->P();
  const int n = dim();

  // P H^T (n x m), touching only the columns of P that H involves.
  auto PHt = work_.PHt.view(n, m);
  PHt.setZero();
  int col = 0;
  for (const StateBlock& b : blocks) {
    PHt.noalias() += P.middleCols(b.offset, b.size) * H.middleCols(col, b.size).transpose();
    col += b.size;
  }
  // S = H P H^T + R, symmetrized.
  auto S_sum = work_.HPHt.view(m, m);
  S_sum = R;
  col = 0;
  for (const StateBlock& b : blocks) {
    S_sum.noalias() += H.middleCols(col, b.size) * PHt.middleRows(b.offset, b.size);
    col += b.size;
  }
  auto S = work_.S.view(m, m);
  S = 0.5 * (S_sum + S_sum.transpose());
  const Eigen::LLT<Eigen::Ref<MatX>> llt(S);  // factorizes S in place
  if (llt.info() != Eigen::Success) {
    result.status = UpdateStatus::kInnovationNotPositiveDefinite;
    return result;
  }
  // W^T = L^-1 (P H^T)^T, so K = W L^-1 and K S K^T = W W^T.
  auto Wt = work_.Wt.view(m, n);
  Wt = PHt.transpose();
  llt.matrixL().solveInPlace(Wt);
  auto Linv_r = work_.Linv_r.view<VecX>(m);
  Linv_r = r;
  llt.matrixL().solveInPlace(Linv_r);
  result.mahalanobis_sq = Linv_r.squaredNorm();
  auto dx = work_.dx.view<VecX>(n);
  dx.noalias() = Wt.transpose() * Linv_r;

  P.selfadjointView<Eigen::Lower>().rankUpdate(Wt.transpose(), -1.0);
  result.health = checkDiagonal(P);
  if (!result.health.ok()) {
    // Undo: a reset of the whole filter would cost more than losing this
    // measurement (docs/filter_state.md "Health").
    P.selfadjointView<Eigen::Lower>().rankUpdate(Wt.transpose(), 1.0);
    mirrorLowerToUpper(P);
    result.status = UpdateStatus::kCovarianceUnhealthy;
    return result;
  }
  mirrorLowerToUpper(P);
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
  if (d > InformationUpdateScratch::kMaxSize)
    throw std::invalid_argument("State::updateInformation: more than kMaxSize columns");
  UpdateResult result;
  if (d == 0) return result;
  if (!Lambda.allFinite() || !g.allFinite()) {
    result.status = UpdateStatus::kNonFiniteInput;
    return result;
  }
  std::unique_ptr<InformationUpdateScratch> local;
  if (scratch == nullptr) {
    local = std::make_unique<InformationUpdateScratch>();
    scratch = local.get();
  }
  InformationUpdateScratch& w = *scratch;
  auto P = this->P();
  const int n = dim();

  // Lambda = F F^T, F = Pi^T L with k = rank(Lambda) columns. (The earlier form,
  // an LU of I + Lambda P_cc and P -= P_xc (A^-1 Lambda) P_xc^T, is the same
  // in exact arithmetic but not symmetric in rounding: over a run it left P
  // indefinite, by -1e-5 after a stop on rendered images, and the updates then
  // failed; docs/filter_state.md "Update from the normal equations".)
  auto L = w.L.view(d, d);
  L.triangularView<Eigen::Lower>() = Lambda;
  const double max_diagonal = Lambda.diagonal().maxCoeff();
  const int k = PivotedCholesky::factorizeInPlace(L, w.pivot.data());
  if (k < d && L.diagonal().tail(d - k).minCoeff() < -std::sqrt(std::numeric_limits<double>::epsilon()) * max_diagonal) {
    result.status = UpdateStatus::kInnovationNotPositiveDefinite;  // Lambda not positive semidefinite
    return result;
  }
  if (k == 0) return result;  // no information
  auto F = w.F.view(d, k);
  for (int i = 0; i < d; ++i) {  // row i of L (lower trapezoidal) is row pivot[i] of F
    const int filled = std::min<int>(i + 1, k);
    F.row(w.pivot[i]).head(filled) = L.row(i).head(filled);
    F.row(w.pivot[i]).tail(k - filled).setZero();
  }
  // F y = g: the leading k x k block of L is triangular (g is in the range of Lambda).
  auto y = w.y.view<VecX>(k);
  for (int i = 0; i < k; ++i) y(i) = g(w.pivot[i]);
  L.topLeftCorner(k, k).triangularView<Eigen::Lower>().solveInPlace(y);

  // T = P(:, blocks) F, touching only the columns of P the blocks involve.
  auto T = w.T.view(n, k);
  T.setZero();
  int col = 0;
  for (const StateBlock& b : blocks) {
    T.noalias() += P.middleCols(b.offset, b.size) * F.middleRows(col, b.size);
    col += b.size;
  }
  // M = I + F^T P_cc F, with P_cc F the rows of T at the blocks (the LLT reads its lower triangle).
  auto M = w.M.view(k, k);
  M.setIdentity();
  col = 0;
  for (const StateBlock& b : blocks) {
    M.noalias() += F.middleRows(col, b.size).transpose() * T.middleRows(b.offset, b.size);
    col += b.size;
  }
  const Eigen::LLT<Eigen::Ref<MatX>> llt(M);
  if (llt.info() != Eigen::Success) {
    result.status = UpdateStatus::kInnovationNotPositiveDefinite;
    return result;
  }
  // As in update: W^T = L_M^-1 T^T, dx = W L_M^-1 y, P -= W W^T.
  auto Wt = w.Wt.view(k, n);
  Wt = T.transpose();
  llt.matrixL().solveInPlace(Wt);
  llt.matrixL().solveInPlace(y);
  auto dx = w.dx.view<VecX>(n);
  dx.noalias() = Wt.transpose() * y;
  P.selfadjointView<Eigen::Lower>().rankUpdate(Wt.transpose(), -1.0);
  result.health = checkDiagonal(P);
  if (!result.health.ok()) {
    P.selfadjointView<Eigen::Lower>().rankUpdate(Wt.transpose(), 1.0);  // undo, as in update
    mirrorLowerToUpper(P);
    result.status = UpdateStatus::kCovarianceUnhealthy;
    return result;
  }
  mirrorLowerToUpper(P);
  boxplusInPlace(dx);
  return result;
}

void State::resetVelocity(const Vec3& v_G_I, double variance) {
  if (!v_G_I.allFinite() || !std::isfinite(variance) || variance <= 0.0)
    throw std::invalid_argument("State::resetVelocity: the velocity must be finite and the variance positive");
  imu_.v_G_I = v_G_I;
  imu_fej_.v_G_I = v_G_I;
  const int v = StateLayout::kImuOffset + ImuErr::kVel;
  P().middleRows<3>(v).setZero();
  P().middleCols<3>(v).setZero();
  P().block<3, 3>(v, v) = Mat3::Identity() * variance;
}

void State::boxplusInPlace(const Eigen::Ref<const VecX>& dx) {
  if (dx.size() != dim()) {
    throw std::invalid_argument("State::boxplus: dx has size " + std::to_string(dx.size()) + ", state " +
                                std::to_string(dim()));
  }
  imu_ = skidvio::boxplus(imu_, Vec15(dx.segment<StateLayout::kImuDim>(StateLayout::kImuOffset)));
  xi_ += dx.segment<StateLayout::kXiDim>(StateLayout::kXiOffset);
  if (use_manifold_) m_ += dx.segment<StateLayout::kManifoldDim>(StateLayout::kManifoldOffset);
  if (use_camera_time_offset_) t_d_ += dx(cameraTimeOffsetBlock().offset);
  if (use_ground_offset_) z_O_ground_ += dx(groundOffsetBlock().offset);
  for (auto& kv : clones_) {
    Clone& c = kv.second;
    c.T_G_I = skidvio::boxplus(c.T_G_I, Vec6(dx.segment<StateLayout::kCloneDim>(c.offset)));
  }
}

void State::addProcessNoise(const StateBlock& block, const Eigen::Ref<const VecX>& variance) {
  if (block.size <= 0 || block.offset < 0 || block.offset + block.size > dim()) checkBlocks({block}, block.size);
  if (variance.size() != block.size || !variance.allFinite() || (variance.array() < 0.0).any())
    throw std::invalid_argument("State::addProcessNoise: variance must have the block's size, finite and >= 0");
  P().diagonal().segment(block.offset, block.size) += variance;
}

void State::transformBlock6(int offset, const Mat6& A) {
  static_assert(StateLayout::kManifoldDim == 6 && StateLayout::kCloneDim == 6, "6-wide blocks");
  // Into kept storage: every clone is re-linearized at every update, at the same dim().
  transform_rows_.noalias() = A * P().middleRows<6>(offset);  // A P(b, :)
  P().middleRows<6>(offset) = transform_rows_;
  transform_cols_.noalias() = P().middleCols<6>(offset) * A.transpose();  // (A P)(:, b) A^T
  P().middleCols<6>(offset) = transform_cols_;
  const Mat6 P_bb = P().block<6, 6>(offset, offset);
  P().block<6, 6>(offset, offset) = 0.5 * (P_bb + P_bb.transpose());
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
      x1.hasCameraTimeOffset() != x0.hasCameraTimeOffset() || x1.hasGroundOffset() != x0.hasGroundOffset() ||
      x1.clones().size() != x0.clones().size()) {
    throw std::invalid_argument("boxminus(State): the two states have different layouts");
  }
  VecX d(x0.dim());
  d.segment<StateLayout::kImuDim>(StateLayout::kImuOffset) = boxminus(x1.imu(), x0.imu());
  d.segment<StateLayout::kXiDim>(StateLayout::kXiOffset) = x1.xi() - x0.xi();
  if (x0.hasManifold()) {
    d.segment<StateLayout::kManifoldDim>(StateLayout::kManifoldOffset) = x1.manifold() - x0.manifold();
  }
  if (x0.hasCameraTimeOffset()) d(x0.cameraTimeOffsetBlock().offset) = x1.cameraTimeOffset() - x0.cameraTimeOffset();
  if (x0.hasGroundOffset()) d(x0.groundOffsetBlock().offset) = x1.groundOffset() - x0.groundOffset();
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
