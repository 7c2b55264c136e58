#pragma once
/// The filter state and its one dense covariance (DESIGN.md section 4;
/// conventions and derivations in docs/filter_state.md).
///
/// Error-state layout (rows/columns of the covariance):
///   [ IMU (15) | xi (5) | m (6, only when the manifold is enabled) |
///     t_d (1, only when the camera time offset is estimated) |
///     z_O_ground (1, only when the ground offset is estimated) | clones (6 each) ]
/// The IMU, xi and m blocks have fixed offsets (StateLayout), t_d follows m
/// (or xi), z_O_ground follows t_d (or m, or xi), and clones follow in the
/// order they were added, and the offsets of later clones shift down
/// when one is marginalized. Each variable has a boxplus: the IMU and clone
/// rotations are perturbed on the right (R = R_hat Exp(dtheta)), everything
/// else is additive.
///
/// First estimates (FEJ) are kept beside the current estimates:
///   - IMU: the propagated value at the current time, before any update
///     changed it (set by every propagation; see docs/filter_state.md);
///   - clone: the IMU pose at cloning;
///   - xi, m: the value at initialization.
/// Updates never change first estimates.
///
/// The state never prints or exits; covariance trouble is returned as a
/// status (CovarianceHealth, UpdateResult) for the caller to report.
/// Programmer errors (wrong sizes, unknown clone) throw std::invalid_argument.
#include <array>
#include <map>
#include <string>
#include <vector>

#include "core/matrix_buffer.h"
#include "core/pose.h"
#include "core/types.h"
#include "filter/imu_state.h"

namespace skidvio {

using Mat5 = Eigen::Matrix<double, 5, 5>;

/// A contiguous range [offset, offset + size) of the error state.
struct StateBlock {
  int offset = 0;
  int size = 0;
};

/// Fixed offsets and sizes of the error state (see the file comment).
struct StateLayout {
  static constexpr int kImuOffset = 0;
  static constexpr int kImuDim = ImuErr::kDim;  // 15
  static constexpr int kXiOffset = kImuOffset + kImuDim;  // 15
  static constexpr int kXiDim = 5;
  static constexpr int kManifoldOffset = kXiOffset + kXiDim;  // 20, when enabled
  static constexpr int kManifoldDim = 6;
  static constexpr int kCameraTimeOffsetDim = 1;
  static constexpr int kGroundOffsetDim = 1;
  static constexpr int kCloneDim = kPoseDim;  // [dtheta; dp]
};

/// One clone of the IMU pose, T_G_Ik at its timestamp (the map key).
struct Clone {
  Pose T_G_I;      ///< current estimate
  Pose T_G_I_fej;  ///< first estimate: the IMU pose when the clone was made
  int offset = 0;  ///< of its [dtheta; dp] error in the covariance
  /// A camera clone with the time offset t_d in the state stands for the
  /// pose at the capture time, which is t_d after its key: its error is the
  /// IMU pose error at the key plus this times dt_d ([w_I; v_G_I]: the
  /// pose's rate of change, docs/camera_time_offset.md). Zero otherwise.
  Vec6 d_capture_d_time_offset = Vec6::Zero();
  StateBlock block() const { return {offset, StateLayout::kCloneDim}; }
};

/// Everything needed to start a filter; cross covariances start at zero.
struct StateInit {
  TimeNs t_ns = 0;
  ImuState imu;
  Mat15 P_imu = Mat15::Identity();  ///< IMU error covariance, ImuErr order
  Vec5 xi = Vec5::Zero();
  Mat5 P_xi = Mat5::Identity();
  bool use_manifold = false;  ///< when false the state has no m block at all
  Vec6 m = Vec6::Zero();
  Mat6 P_m = Mat6::Identity();
  /// When false the state has no t_d block at all.
  bool use_camera_time_offset = false;
  double camera_time_offset_s = 0.0;      ///< t_d, s: beyond camera.time_offset_s
  double P_camera_time_offset = 1e-4;     ///< s^2
  /// When false the state has no z_O_ground block at all.
  bool use_ground_offset = false;
  double ground_offset_m = 0.0;    ///< z_O_ground, m (ground_feature.h)
  double P_ground_offset = 1e-4;   ///< m^2
  /// Covariance storage for this many clones is allocated at construction,
  /// so that adding and removing clones in a full window never allocates
  /// (issue 21). 0: the storage grows to the largest size reached.
  int reserve_clones = 0;
};

/// What checkHealth looks at.
enum class HealthCheckLevel {
  kDiagonal,  ///< O(n): diagonal finite and positive
  kFull,      ///< also every entry finite, symmetric, |correlation| <= 1, Cholesky succeeds
};

enum class CovarianceProblem {
  kNone,
  kNonFinite,            ///< NaN or inf at (row, col)
  kNonPositiveDiagonal,  ///< P(row, row) <= 0
  kAsymmetric,           ///< P(row, col) != P(col, row) beyond rounding
  kCorrelationAboveOne,  ///< |P(row, col)| > sqrt(P(row, row) P(col, col))
  kNotPositiveDefinite,  ///< Cholesky failed (row = col = -1)
};

/// Result of State::checkHealth; describe() gives a sentence for the caller's log.
struct CovarianceHealth {
  CovarianceProblem problem = CovarianceProblem::kNone;
  int row = -1;
  int col = -1;
  double value = 0.0;
  bool ok() const { return problem == CovarianceProblem::kNone; }
  std::string describe() const;
};

enum class UpdateStatus {
  kOk,
  kNonFiniteInput,                 ///< H, r or R has NaN/inf; nothing changed
  kInnovationNotPositiveDefinite,  ///< S = H P H^T + R failed Cholesky; nothing changed
  kCovarianceUnhealthy,            ///< not applied: it would have left a bad diagonal of P (see health);
                                   ///< P restored (to rounding), x unchanged
};

/// Work matrices of State::updateInformation (their values mean nothing to the
/// caller); reused when the sizes repeat, as they do once the window is full.
struct InformationUpdateScratch {
  static constexpr int kMaxSize = 1024;  ///< columns d of Lambda
  MatrixBuffer L;      ///< Lambda, then its pivoted Cholesky factor (d x d)
  MatrixBuffer F;      ///< F = Pi^T L, Lambda = F F^T (d x k)
  MatrixBuffer T;      ///< P(:, blocks) F (n x k)
  MatrixBuffer M;      ///< I + F^T P_cc F, then its Cholesky factor (k x k)
  MatrixBuffer Wt, y;  ///< L_M^-1 T^T (k x n); the whitened residual (k)
  MatrixBuffer dx;
  std::array<int, kMaxSize> pivot{};
};

/// What State::update did.
struct UpdateResult {
  UpdateStatus status = UpdateStatus::kOk;
  double mahalanobis_sq = 0.0;  ///< r^T S^-1 r (chi-square with `dof` degrees of freedom)
  int dof = 0;                  ///< number of residual rows
  CovarianceHealth health;      ///< diagonal check after the update (of the rejected P if kCovarianceUnhealthy)
  bool ok() const { return status == UpdateStatus::kOk; }
  /// Which check refused the update, for the caller's event ("innovation
  /// covariance not positive definite (12 rows)").
  std::string describe() const;
};

class State {
 public:
  /// Throws std::invalid_argument when a prior covariance is not finite,
  /// not symmetric, or has a non-positive diagonal.
  explicit State(const StateInit& init);

  // --- layout -------------------------------------------------------------

  /// Time of the IMU state, ns.
  TimeNs timeNs() const { return t_ns_; }
  /// Size of the error state (rows of the covariance).
  int dim() const { return dim_; }

  static constexpr StateBlock imuBlock() { return {StateLayout::kImuOffset, StateLayout::kImuDim}; }
  /// The IMU pose [dtheta; dp], the part a clone copies.
  static constexpr StateBlock imuPoseBlock() { return {StateLayout::kImuOffset, ImuErr::kPoseDim}; }
  static constexpr StateBlock xiBlock() { return {StateLayout::kXiOffset, StateLayout::kXiDim}; }
  /// Throws std::invalid_argument when the manifold is disabled.
  StateBlock manifoldBlock() const;
  /// The camera time offset t_d; throws std::invalid_argument when it is not estimated.
  StateBlock cameraTimeOffsetBlock() const;
  /// The ground offset z_O_ground; throws std::invalid_argument when it is not estimated.
  StateBlock groundOffsetBlock() const;
  /// Throws std::invalid_argument when there is no clone at t_ns.
  StateBlock cloneBlock(TimeNs t_ns) const { return clone(t_ns).block(); }

  // --- values -------------------------------------------------------------

  const ImuState& imu() const { return imu_; }
  const ImuState& imuFej() const { return imu_fej_; }
  const Vec5& xi() const { return xi_; }
  const Vec5& xiFej() const { return xi_fej_; }
  bool hasManifold() const { return use_manifold_; }
  /// Throws std::invalid_argument when the manifold is disabled.
  const Vec6& manifold() const;
  const Vec6& manifoldFej() const;
  bool hasCameraTimeOffset() const { return use_camera_time_offset_; }
  /// t_d, s (0 when it is not estimated): the frames' capture time on the
  /// IMU clock is their stamp + camera.time_offset_s + t_d.
  double cameraTimeOffset() const { return t_d_; }
  bool hasGroundOffset() const { return use_ground_offset_; }
  /// z_O_ground, m (0 when it is not estimated): the height in the odometer
  /// frame O of the ground the camera sees (ground_feature.h).
  double groundOffset() const { return z_O_ground_; }

  /// Clones by timestamp (oldest first).
  const std::map<TimeNs, Clone>& clones() const { return clones_; }
  bool hasClone(TimeNs t_ns) const { return clones_.count(t_ns) > 0; }
  /// Throws std::invalid_argument when there is no clone at t_ns.
  const Clone& clone(TimeNs t_ns) const;

  // --- covariance ---------------------------------------------------------

  /// The covariance, dim() x dim(), a view of the state's kept storage laid
  /// out as a MatX of that size (valid until the next clone is added or removed).
  Eigen::Map<const MatX, Eigen::AlignedMax> covariance() const { return P(); }
  /// The joint covariance of the stacked blocks (in the order given).
  MatX covarianceOf(const std::vector<StateBlock>& blocks) const;
  /// H P H^T for a compact H over `blocks` (as in update); e.g. for a
  /// chi-square gate before deciding to update.
  MatX projectCovariance(const MatX& H, const std::vector<StateBlock>& blocks) const;
  /// The same into HPHt (resized to H.rows() square; kept by a caller that
  /// gates every keyframe, so that it does not allocate).
  void projectCovariance(const MatX& H, const std::vector<StateBlock>& blocks, MatX& HPHt) const;

  /// Checks the covariance; never throws, prints or exits.
  CovarianceHealth checkHealth(HealthCheckLevel level = HealthCheckLevel::kDiagonal) const;

  // --- operations ---------------------------------------------------------

  /// Moves the IMU state to t_ns (>= timeNs()) after an IMU propagation:
  ///   imu = imu_propagated, and its first estimate too;
  ///   P_II = Phi P_II Phi^T + Qd_imu,  P_I,rest = Phi P_I,rest  (only the blocks that change);
  ///   P_xi += diag(Qd_xi_diag)  (xi's random walk; m's is the manifold updater's).
  /// Phi, Qd_imu: 15x15 in ImuErr order, over the whole interval (imu_propagator.h).
  void applyImuPropagation(TimeNs t_ns, const ImuState& imu_propagated, const Mat15& Phi,
                           const Mat15& Qd_imu, const Vec5& Qd_xi_diag);

  /// Adds a clone of the current IMU pose T_G_I at timeNs(), appended at the
  /// end of the covariance: its rows/columns copy the IMU pose rows/columns
  /// (the clone's error is the IMU pose error), cross terms included.
  /// With d_capture_d_time_offset (needs the t_d block; a camera clone, see
  /// Clone) the clone's error is the IMU pose error + that times dt_d, and
  /// its rows are those of the map [I_6 0 .. d_capture_d_time_offset ..].
  /// Returns the clone's key. Throws std::invalid_argument when a clone with
  /// this timestamp exists, or for a non-zero d_capture_d_time_offset without t_d.
  TimeNs augmentClone(const Vec6& d_capture_d_time_offset = Vec6::Zero());

  /// Removes the clone at t_ns and its rows/columns; later clones' offsets
  /// shift down by 6. Throws std::invalid_argument when there is no such clone.
  void marginalizeClone(TimeNs t_ns);

  /// EKF update with a residual r = z - h(x_hat) ~ H dx + n, n ~ N(0, R).
  /// Compact form: the columns of H are the blocks in `blocks`, in that order
  /// (a block given twice counts as the sum of its columns). Standard form,
  /// computed symmetric (docs/filter_state.md "Update"):
  ///   S = H P H^T + R = L L^T,  W = P H^T L^-T,
  ///   dx = W L^-1 r,  P <- P - W W^T,  x <- x [+] dx  (every variable).
  /// If P - W W^T has a non-positive or non-finite diagonal (P was numerically
  /// indefinite along a direction the measurement pins: docs/filter_state.md
  /// "Health"), W W^T is added back, x is left alone and the result is
  /// kCovarianceUnhealthy. First estimates are not touched. Throws std::invalid_argument on
  /// inconsistent sizes or blocks outside the state.
  UpdateResult update(const Eigen::Ref<const MatX>& H, const std::vector<StateBlock>& blocks,
                      const Eigen::Ref<const VecX>& r, const Eigen::Ref<const MatX>& R);
  /// Dense form: H has dim() columns.
  UpdateResult update(const MatX& H_full, const VecX& r, const MatX& R);

  /// The same EKF update from the measurement's normal equations over
  /// `blocks` (compact, as in update): Lambda = H^T R^-1 H (symmetric positive
  /// semidefinite, d x d), g = H^T R^-1 r. Lambda = F F^T by a pivoted
  /// Cholesky (k = rank columns), F y = g; then it is the Kalman update with
  /// the k whitened rows F^T, unit noise and residual y
  /// (docs/filter_state.md "Update from the normal equations"):
  ///   M = I + F^T P_cc F  (eigenvalues >= 1),  W = P_xc F L_M^-T,
  ///   dx = W L_M^-1 y,   P <- P - W W^T;
  /// undone, as in update, when it would leave a bad diagonal.
  /// For a tall H (many more rows than d, e.g. the stacked MSCKF features) it
  /// skips forming or compressing H. The result has dof = 0 and
  /// mahalanobis_sq = 0: r itself is not known here. kInnovationNotPositiveDefinite
  /// when Lambda has a negative pivot beyond rounding (not positive
  /// semidefinite) or M fails Cholesky; nothing changed then. `scratch`
  /// (optional): the intermediate matrices, kept by a
  /// caller that updates every keyframe so that a steady run neither allocates
  /// nor page-faults them (about 0.2 MB for 11 clones). Throws
  /// std::invalid_argument on inconsistent sizes.
  UpdateResult updateInformation(const MatX& Lambda, const VecX& g, const std::vector<StateBlock>& blocks,
                                 InformationUpdateScratch* scratch = nullptr);

  /// x <- x [+] dx for the whole state (dx of size dim()): IMU and clones
  /// through their boxplus, xi, m and t_d additively. First estimates unchanged.
  void boxplusInPlace(const Eigen::Ref<const VecX>& dx);

  /// Adds `variance` (>= 0, block.size entries) to the diagonal of a block of
  /// P: process noise injected outside a propagation, e.g. when the terrain
  /// under the robot changed and xi must be let free again.
  void addProcessNoise(const StateBlock& block, const Eigen::Ref<const VecX>& variance);

  /// Recovery from a diverged velocity (filter/divergence_monitor.h): the
  /// velocity and its first estimate become v_G_I, its rows and columns of P
  /// are cleared and its diagonal set to `variance` (m^2/s^2, > 0). Dropping
  /// the correlations of one block keeps P positive definite.
  void resetVelocity(const Vec3& v_G_I, double variance);

  /// Replaces m by m_new = f(m), a change of parametrization with Jacobian
  /// d_new_d_old (e.g. re-anchoring the manifold at a new origin): the rows
  /// and columns of m in P are multiplied by it, and m and its first
  /// estimate become m_new. Throws std::invalid_argument when disabled.
  void reparameterizeManifold(const Mat6& d_new_d_old, const Vec6& m_new);

  /// Moves the first estimate of the clone at t_ns to its current estimate
  /// (T_G_I_fej <- T_G_I) and re-expresses its error accordingly: the clone's
  /// rows and columns of P are multiplied by d_new_d_old (6x6, [dtheta; dp]),
  /// e.g. cloneRelinearizationJacobian(T_G_I_fej, T_G_I) so that the filter's
  /// unobservable directions follow the new linearization point
  /// (filter/clone_relinearization.h). Throws std::invalid_argument when there
  /// is no clone at t_ns.
  void resetCloneFirstEstimate(TimeNs t_ns, const Mat6& d_new_d_old);

 private:
  /// P <- A P A^T on the 6 rows and columns at offset (a clone or m), symmetric.
  void transformBlock6(int offset, const Mat6& A);
  void checkBlocks(const std::vector<StateBlock>& blocks, int h_cols) const;

  TimeNs t_ns_ = 0;
  ImuState imu_;
  ImuState imu_fej_;
  Vec5 xi_ = Vec5::Zero();
  Vec5 xi_fej_ = Vec5::Zero();
  bool use_manifold_ = false;
  Vec6 m_ = Vec6::Zero();
  Vec6 m_fej_ = Vec6::Zero();
  bool use_camera_time_offset_ = false;
  double t_d_ = 0.0;
  bool use_ground_offset_ = false;
  double z_O_ground_ = 0.0;
  std::map<TimeNs, Clone> clones_;
  /// The map node of the last marginalized clone, reused by the next
  /// augmentClone. A cache: a copied state starts without one.
  struct SpareNode {
    std::map<TimeNs, Clone>::node_type node;
    SpareNode() = default;
    SpareNode(const SpareNode&) {}
    SpareNode& operator=(const SpareNode&) { return *this; }
  };
  SpareNode spare_clone_node_;

  /// P, dim_ x dim_, packed column-major at the front of P_storage_ exactly
  /// as a MatX of that size (outer stride dim_), so the arithmetic on it is
  /// the arithmetic on a MatX. The storage is kept when clones come and go
  /// (StateInit::reserve_clones) instead of a new matrix for each size.
  Eigen::Map<MatX, Eigen::AlignedMax> P() { return {P_storage_.data(), dim_, dim_}; }
  Eigen::Map<const MatX, Eigen::AlignedMax> P() const { return {P_storage_.data(), dim_, dim_}; }
  /// Re-lays P from dim_ to n (the top-left min(dim_, n) square kept; new
  /// entries undefined), in place: grows the storage only past its size.
  void resizeCovariance(int n);
  int dim_ = 0;
  VecX P_storage_;

  /// Work of the updates and of clone augmentation; no meaning between calls.
  /// Mutable: projectCovariance is const. The state is used from one thread.
  struct Work {
    MatrixBuffer HP, HPHt, PHt, S, Wt, Linv_r, dx, clone_rows, imu_rest;
  };
  mutable Work work_;
  MatX transform_rows_, transform_cols_;  ///< work of transformBlock6 (no meaning between calls)
};

/// The whole state moved by dx (a copy), for tests and numerical Jacobians.
State boxplus(const State& x, const VecX& dx);

/// boxminus(boxplus(x0, d), x0) == d. Both states must have the same layout
/// (same clone timestamps and offsets, manifold, t_d and z_O_ground on/off); otherwise throws
/// std::invalid_argument.
VecX boxminus(const State& x1, const State& x0);

}  // namespace skidvio
