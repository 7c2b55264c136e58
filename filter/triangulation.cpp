#include "filter/triangulation.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skidvio {
namespace {

void checkSizes(const std::vector<Pose>& T_G_C, const std::vector<Vec2>& xy, int anchor_index,
                const char* where) {
  if (T_G_C.size() != xy.size()) {
    throw std::invalid_argument(std::string(where) + ": " + std::to_string(T_G_C.size()) + " poses but " +
                                std::to_string(xy.size()) + " observations");
  }
  if (anchor_index < 0 || (!xy.empty() && anchor_index >= static_cast<int>(xy.size()))) {
    throw std::invalid_argument(std::string(where) + ": anchor index " + std::to_string(anchor_index) +
                                " out of range");
  }
}

bool allFinite(const std::vector<Pose>& T_G_C, const std::vector<Vec2>& xy) {
  for (std::size_t i = 0; i < xy.size(); ++i) {
    if (!xy[i].allFinite() || !T_G_C[i].R.allFinite() || !T_G_C[i].p.allFinite()) return false;
  }
  return true;
}

/// Status of a depth against the options: behind, too close, too far, or kOk.
TriangulationStatus depthStatus(double depth, const TriangulationOptions& options) {
  if (!std::isfinite(depth)) return TriangulationStatus::kNotFinite;
  if (depth <= 0.0) return TriangulationStatus::kBehindCamera;
  if (depth < options.min_depth) return TriangulationStatus::kTooClose;
  if (depth > options.max_depth) return TriangulationStatus::kTooFar;
  return TriangulationStatus::kOk;
}

/// cameraPoses into a vector whose capacity is kept.
void cameraPosesInto(const std::vector<CloneObservation>& observations, const Pose& T_I_C, std::vector<Pose>* T_G_C) {
  T_G_C->clear();
  for (const CloneObservation& obs : observations) T_G_C->push_back(obs.T_G_I * T_I_C);
}

/// Relative poses T_Ci_A of every view with respect to the anchor camera.
void posesFromAnchor(const std::vector<Pose>& T_G_C, int anchor_index, std::vector<Pose>* T_C_A) {
  const Pose& T_G_A = T_G_C[static_cast<std::size_t>(anchor_index)];
  T_C_A->clear();
  for (const Pose& T : T_G_C) T_C_A->push_back(T.inverse() * T_G_A);
}

/// Sum of squared reprojection errors; false when the point is not in front of
/// the anchor (rho <= 0) or of some view (h_z <= 0).
bool inverseDepthCost(const std::vector<Pose>& T_C_A, const std::vector<Vec2>& xy, const Vec3& x,
                      double* cost) {
  if (!(x.z() > 0.0)) return false;
  double c = 0.0;
  for (std::size_t i = 0; i < xy.size(); ++i) {
    double h_z = 0.0;
    const Vec2 pred = projectInverseDepth(T_C_A[i], x, nullptr, &h_z);
    if (!(h_z > 0.0)) return false;
    c += (xy[i] - pred).squaredNorm();
  }
  *cost = c;
  return std::isfinite(c);
}

}  // namespace

const char* toString(TriangulationStatus status) {
  switch (status) {
    case TriangulationStatus::kOk: return "ok";
    case TriangulationStatus::kTooFewObservations: return "too few observations";
    case TriangulationStatus::kNotFinite: return "not finite";
    case TriangulationStatus::kIllConditioned: return "ill-conditioned (too little parallax)";
    case TriangulationStatus::kBehindCamera: return "behind camera";
    case TriangulationStatus::kTooClose: return "too close";
    case TriangulationStatus::kTooFar: return "too far";
    case TriangulationStatus::kInsufficientBaseline: return "insufficient baseline";
    case TriangulationStatus::kNotConverged: return "not converged";
    case TriangulationStatus::kLargeReprojectionError: return "large reprojection error";
  }
  return "unknown";
}

std::vector<Pose> cameraPoses(const std::vector<CloneObservation>& observations, const Pose& T_I_C) {
  std::vector<Pose> T_G_C;
  cameraPosesInto(observations, T_I_C, &T_G_C);
  return T_G_C;
}

TriangulationResult triangulateLinear(const std::vector<Pose>& T_G_C, const std::vector<Vec2>& xy,
                                      int anchor_index, const TriangulationOptions& options) {
  checkSizes(T_G_C, xy, anchor_index, "triangulateLinear");
  TriangulationResult result;
  result.anchor_index = anchor_index;
  if (xy.size() < 2) {
    result.status = TriangulationStatus::kTooFewObservations;
    return result;
  }
  if (!allFinite(T_G_C, xy)) {
    result.status = TriangulationStatus::kNotFinite;
    return result;
  }

  // Rays in the anchor frame: camera centre c_i = p_A_Ci, unit bearing b_i.
  const Pose T_A_G = T_G_C[static_cast<std::size_t>(anchor_index)].inverse();
  Mat3 A = Mat3::Zero();
  Vec3 rhs = Vec3::Zero();
  for (std::size_t i = 0; i < xy.size(); ++i) {
    const Pose T_A_Ci = T_A_G * T_G_C[i];
    const Vec3 b = (T_A_Ci.R * Vec3(xy[i].x(), xy[i].y(), 1.0)).normalized();
    const Mat3 B_perp = Mat3::Identity() - b * b.transpose();  // projector orthogonal to the ray
    A += B_perp;
    rhs += B_perp * T_A_Ci.p;
  }

  // A is symmetric positive semi-definite: its singular values are its eigenvalues.
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(A, Eigen::EigenvaluesOnly);
  const Vec3 ev = eig.eigenvalues();  // ascending
  result.condition_number = ev(0) > 0.0 ? ev(2) / ev(0) : std::numeric_limits<double>::infinity();
  if (!(result.condition_number <= options.max_condition_number)) {
    result.status = TriangulationStatus::kIllConditioned;
    return result;
  }

  result.p_A_f = A.ldlt().solve(rhs);
  result.p_G_f = T_G_C[static_cast<std::size_t>(anchor_index)] * result.p_A_f;
  if (!result.p_A_f.allFinite()) {
    result.status = TriangulationStatus::kNotFinite;
    return result;
  }
  result.status = depthStatus(result.p_A_f.z(), options);
  return result;
}

Vec2 projectInverseDepth(const Pose& T_Ci_A, const Vec3& alpha_beta_rho, Mat23* d_xy_d_abr, double* h_z) {
  // h = rho * p_Ci_f = R_Ci_A [alpha; beta; 1] + rho p_Ci_A, linear in [alpha, beta, rho].
  const Vec3 h = T_Ci_A.R * Vec3(alpha_beta_rho.x(), alpha_beta_rho.y(), 1.0) + alpha_beta_rho.z() * T_Ci_A.p;
  const double inv_z = 1.0 / h.z();
  const Vec2 xy(h.x() * inv_z, h.y() * inv_z);
  if (h_z != nullptr) *h_z = h.z();
  if (d_xy_d_abr != nullptr) {
    Mat23 d_xy_d_h;
    d_xy_d_h << inv_z, 0.0, -xy.x() * inv_z,
                0.0, inv_z, -xy.y() * inv_z;
    Mat3 d_h_d_abr;
    d_h_d_abr.col(0) = T_Ci_A.R.col(0);
    d_h_d_abr.col(1) = T_Ci_A.R.col(1);
    d_h_d_abr.col(2) = T_Ci_A.p;
    *d_xy_d_abr = d_xy_d_h * d_h_d_abr;
  }
  return xy;
}

TriangulationResult refineInverseDepth(const std::vector<Pose>& T_G_C, const std::vector<Vec2>& xy,
                                       int anchor_index, const Vec3& p_A_f_init,
                                       const TriangulationOptions& options, TriangulationScratch* scratch) {
  checkSizes(T_G_C, xy, anchor_index, "refineInverseDepth");
  TriangulationResult result;
  result.anchor_index = anchor_index;
  result.p_A_f = p_A_f_init;
  const Pose& T_G_A = T_G_C[static_cast<std::size_t>(anchor_index)];
  result.p_G_f = T_G_A * p_A_f_init;
  if (xy.size() < 2) {
    result.status = TriangulationStatus::kTooFewObservations;
    return result;
  }
  if (!p_A_f_init.allFinite() || !allFinite(T_G_C, xy)) {
    result.status = TriangulationStatus::kNotFinite;
    return result;
  }
  if (!(p_A_f_init.z() > 0.0)) {
    result.status = TriangulationStatus::kBehindCamera;
    return result;
  }

  std::vector<Pose> local;
  std::vector<Pose>& T_C_A = scratch != nullptr ? scratch->T_C_A : local;
  posesFromAnchor(T_G_C, anchor_index, &T_C_A);
  Vec3 x(p_A_f_init.x() / p_A_f_init.z(), p_A_f_init.y() / p_A_f_init.z(), 1.0 / p_A_f_init.z());
  double cost = 0.0;
  if (!inverseDepthCost(T_C_A, xy, x, &cost)) {
    result.status = TriangulationStatus::kBehindCamera;
    return result;
  }

  double lambda = options.initial_lambda;
  bool converged = cost == 0.0;
  int iterations = 0;
  Mat3 JtJ;
  Vec3 Jte;
  bool need_linearization = true;
  while (!converged && iterations < options.max_iterations) {
    if (need_linearization) {
      JtJ.setZero();
      Jte.setZero();
      for (std::size_t i = 0; i < xy.size(); ++i) {
        Mat23 J;
        const Vec2 e = xy[i] - projectInverseDepth(T_C_A[i], x, &J);
        JtJ += J.transpose() * J;
        Jte += J.transpose() * e;
      }
      need_linearization = false;
    }
    ++iterations;
    Mat3 damped = JtJ;
    damped.diagonal() += lambda * JtJ.diagonal();
    const Vec3 dx = damped.ldlt().solve(Jte);
    if (!dx.allFinite()) break;
    const Vec3 x_new = x + dx;
    double cost_new = 0.0;
    const bool valid = inverseDepthCost(T_C_A, xy, x_new, &cost_new);
    const bool small_step = dx.norm() <= options.step_tolerance * (x.norm() + options.step_tolerance);
    if (valid && cost_new <= cost) {
      const bool small_decrease = cost - cost_new <= options.cost_tolerance * cost;
      x = x_new;
      cost = cost_new;
      lambda = std::max(lambda / 10.0, 1e-12);
      need_linearization = true;
      converged = small_step || small_decrease || cost == 0.0;
    } else {
      // Rejected: the minimum is reached when even a tiny step cannot decrease the cost.
      if (small_step) {
        converged = true;
        break;
      }
      lambda *= 10.0;
      if (lambda > options.max_lambda) {
        converged = true;
        break;
      }
    }
  }

  result.iterations = iterations;
  result.p_A_f = Vec3(x.x(), x.y(), 1.0) / x.z();
  result.p_G_f = T_G_A * result.p_A_f;
  if (!result.p_A_f.allFinite()) {
    result.status = TriangulationStatus::kNotFinite;
  } else {
    result.status = converged ? TriangulationStatus::kOk : TriangulationStatus::kNotConverged;
  }
  return result;
}

TriangulationResult triangulateFeature(const std::vector<CloneObservation>& observations, const Pose& T_I_C,
                                       const TriangulationOptions& options, int anchor_index,
                                       TriangulationScratch* scratch) {
  TriangulationScratch local;
  TriangulationScratch& w = scratch != nullptr ? *scratch : local;
  const std::vector<Pose>& T_G_C = w.T_G_C;
  cameraPosesInto(observations, T_I_C, &w.T_G_C);
  std::vector<Vec2>& xy = w.xy;
  xy.clear();
  for (const CloneObservation& obs : observations) xy.push_back(obs.xy);

  const TriangulationResult linear = triangulateLinear(T_G_C, xy, anchor_index, options);
  if (!linear.ok()) return linear;

  TriangulationResult result = refineInverseDepth(T_G_C, xy, anchor_index, linear.p_A_f, options, &w);
  result.condition_number = linear.condition_number;
  if (!result.ok()) return result;

  // Checks in every view: depth range, baseline, reprojection error.
  const Pose& T_G_A = T_G_C[static_cast<std::size_t>(anchor_index)];
  double max_baseline = 0.0;
  double max_error = 0.0;
  for (std::size_t i = 0; i < xy.size(); ++i) {
    const Pose T_Ci_G = T_G_C[i].inverse();
    const Vec3 p_Ci_f = T_Ci_G * result.p_G_f;
    const TriangulationStatus depth = depthStatus(p_Ci_f.z(), options);
    if (depth != TriangulationStatus::kOk) {
      result.status = depth;
      return result;
    }
    max_baseline = std::max(max_baseline, (T_G_C[i].p - T_G_A.p).norm());
    max_error = std::max(max_error, (xy[i] - p_Ci_f.head<2>() / p_Ci_f.z()).norm());
  }
  result.max_reprojection_error = max_error;
  if (!(result.p_A_f.norm() <= options.max_depth_to_baseline * max_baseline)) {
    result.status = TriangulationStatus::kInsufficientBaseline;
  } else if (!(max_error <= options.max_reprojection_error)) {
    result.status = TriangulationStatus::kLargeReprojectionError;
  }
  return result;
}

}  // namespace skidvio
