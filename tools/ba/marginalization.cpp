#include "tools/ba/marginalization.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <stdexcept>

namespace skidvio::ba {
namespace {

using RowMajorMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

VecX tangentMinus(const ParameterBlock& b, const double* y, const double* x) {
  VecX d(b.tangentSize());
  if (b.constant) return d;
  if (b.manifold) {
    b.manifold->Minus(y, x, d.data());
  } else {
    for (int k = 0; k < b.ambient_size; ++k) d(k) = y[k] - x[k];
  }
  return d;
}

// Jacobi scaling D = diag(A)^-1/2: the window's variables differ by ~1e12 in
// information (a bias walk against a manifold curvature), and an eigenvalue
// threshold relative to the largest would drop the weak directions of the
// unscaled matrix; dropping them from an inverse that is subtracted (the
// Schur complement) leaves information that marginalization must remove.
VecX jacobiScale(const MatX& A) {
  VecX d(A.rows());
  for (int i = 0; i < A.rows(); ++i) d(i) = A(i, i) > 0.0 ? 1.0 / std::sqrt(A(i, i)) : 1.0;
  return d;
}

// Pseudo-inverse over the eigenvalues of the scaled matrix above
// relative_threshold of its largest (D (D A D)^+ D).
MatX symmetricPseudoInverse(const MatX& A, double relative_threshold) {
  const VecX d = jacobiScale(A);
  const MatX S = d.asDiagonal() * (0.5 * (A + A.transpose())) * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<MatX> es(S);
  const VecX& ev = es.eigenvalues();
  const double limit = relative_threshold * std::max(ev.cwiseAbs().maxCoeff(), 1e-300);
  VecX inv = VecX::Zero(ev.size());
  for (int i = 0; i < ev.size(); ++i)
    if (ev(i) > limit) inv(i) = 1.0 / ev(i);
  return d.asDiagonal() * es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose() * d.asDiagonal();
}

}  // namespace

int LinearSystem::indexOf(const double* x) const {
  const auto it = index.find(x);
  return it == index.end() ? -1 : it->second;
}

VecX evaluateTangent(const ResidualTerm& t, std::vector<MatX>* J) {
  const int m = t.cost->num_residuals();
  const std::size_t nb = t.blocks.size();
  std::vector<const double*> params(nb);
  std::vector<RowMajorMatX> J_ambient(nb);
  std::vector<double*> J_ptrs(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    params[i] = t.blocks[i].x;
    J_ambient[i].resize(m, t.blocks[i].ambient_size);
    J_ptrs[i] = J_ambient[i].data();
  }
  VecX r(m);
  if (!t.cost->Evaluate(params.data(), r.data(), J_ptrs.data()))
    throw std::runtime_error("evaluateTangent: a factor failed to evaluate");
  J->resize(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    const ParameterBlock& b = t.blocks[i];
    if (b.constant) {
      (*J)[i] = MatX(m, 0);
    } else if (b.manifold) {
      RowMajorMatX P(b.ambient_size, b.tangentSize());
      b.manifold->PlusJacobian(b.x, P.data());
      (*J)[i] = J_ambient[i] * P;
    } else {
      (*J)[i] = J_ambient[i];
    }
  }
  return r;
}

LinearSystem linearize(const std::vector<ResidualTerm>& terms, const std::vector<double*>& first,
                       const LinearizationPointOf& lin_point) {
  LinearSystem sys;
  auto add_block = [&](const ParameterBlock& b) {
    if (sys.indexOf(b.x) >= 0) return;
    sys.index[b.x] = static_cast<int>(sys.blocks.size());
    sys.blocks.push_back(b);
    sys.offsets.push_back(sys.dim);
    sys.dim += b.tangentSize();
  };
  for (double* x : first) {
    bool found = false;
    for (const ResidualTerm& t : terms)
      for (const ParameterBlock& b : t.blocks)
        if (!found && b.x == x) add_block(b), found = true;
    if (!found) throw std::invalid_argument("linearize: a block of `first` is in no term");
  }
  for (const ResidualTerm& t : terms)
    for (const ParameterBlock& b : t.blocks) add_block(b);
  sys.H = MatX::Zero(sys.dim, sys.dim);
  sys.g = VecX::Zero(sys.dim);

  std::vector<MatX> J;
  for (const ResidualTerm& t : terms) {
    const std::size_t nb = t.blocks.size();
    VecX r = evaluateTangent(t, &J);
    if (t.loss) {
      double rho[3];
      t.loss->Evaluate(r.squaredNorm(), rho);
      const double w = std::sqrt(std::max(rho[1], 0.0));
      r *= w;
      for (MatX& Ji : J) Ji *= w;
    }
    if (lin_point) {
      for (std::size_t i = 0; i < nb; ++i)
        if (const std::vector<double>* x_lin = lin_point(t.blocks[i].x))
          r -= J[i] * tangentMinus(t.blocks[i], t.blocks[i].x, x_lin->data());
    }
    for (std::size_t i = 0; i < nb; ++i) {
      const int oi = sys.offsets[sys.indexOf(t.blocks[i].x)];
      const int ni = t.blocks[i].tangentSize();
      sys.g.segment(oi, ni) += J[i].transpose() * r;
      for (std::size_t k = 0; k < nb; ++k) {
        const int ok = sys.offsets[sys.indexOf(t.blocks[k].x)];
        sys.H.block(oi, ok, ni, t.blocks[k].tangentSize()) += J[i].transpose() * J[k];
      }
    }
  }
  return sys;
}

void schurComplement(const MatX& H, const VecX& g, int n, MatX* H_kept, VecX* g_kept) {
  const int k = static_cast<int>(H.rows()) - n;
  const MatX H_mm_inv = symmetricPseudoInverse(H.topLeftCorner(n, n), 1e-12);
  const MatX H_km_Hinv = H.bottomLeftCorner(k, n) * H_mm_inv;
  *H_kept = H.bottomRightCorner(k, k) - H_km_Hinv * H.topRightCorner(n, k);
  *H_kept = 0.5 * (*H_kept + H_kept->transpose());
  *g_kept = g.tail(k) - H_km_Hinv * g.head(n);
}

std::unique_ptr<LinearPrior> marginalize(const std::vector<ResidualTerm>& terms,
                                         const std::vector<double*>& marginalized, const LinearPrior* old_prior,
                                         bool keep_linearization_points) {
  LinearizationPointOf lin_point = [old_prior, keep_linearization_points](const double* x) -> const std::vector<double>* {
    return old_prior && keep_linearization_points ? old_prior->linearizationPointOf(x) : nullptr;
  };
  const LinearSystem sys = linearize(terms, marginalized, lin_point);
  int n_marg = 0;
  for (double* x : marginalized) n_marg += sys.blocks[sys.indexOf(x)].tangentSize();
  MatX H;
  VecX g;
  schurComplement(sys.H, sys.g, n_marg, &H, &g);

  // Scaled, D H D = V S V^T over the eigenvalues that carry information:
  // J = S^1/2 V^T D^-1, r0 = S^-1/2 V^T D g, so J^T J = H and J^T r0 = g.
  const VecX d = jacobiScale(H);
  const Eigen::SelfAdjointEigenSolver<MatX> es(d.asDiagonal() * H * d.asDiagonal());
  const VecX& ev = es.eigenvalues();
  const double limit = 1e-12 * std::max(ev.cwiseAbs().maxCoeff(), 1e-300);
  std::vector<int> keep;
  for (int i = 0; i < ev.size(); ++i)
    if (ev(i) > limit) keep.push_back(i);
  MatX J(keep.size(), H.cols());
  VecX r0(keep.size());
  const VecX d_g = d.cwiseProduct(g);
  for (std::size_t row = 0; row < keep.size(); ++row) {
    const int i = keep[row];
    const double s = std::sqrt(ev(i));
    J.row(row) = s * es.eigenvectors().col(i).transpose() * d.cwiseInverse().asDiagonal();
    r0(row) = es.eigenvectors().col(i).dot(d_g) / s;
  }

  // Constant blocks have no columns: the prior leaves them out.
  std::vector<ParameterBlock> kept;
  for (auto it = sys.blocks.begin() + static_cast<long>(marginalized.size()); it != sys.blocks.end(); ++it)
    if (it->tangentSize() > 0) kept.push_back(*it);
  std::vector<std::vector<double>> lin_points;
  for (const ParameterBlock& b : kept) {
    const std::vector<double>* old = lin_point(b.x);
    lin_points.push_back(old ? *old : std::vector<double>(b.x, b.x + b.ambient_size));
  }
  return std::make_unique<LinearPrior>(std::move(kept), std::move(lin_points), std::move(J), std::move(r0));
}

MatX marginalCovariance(const std::vector<ResidualTerm>& terms, const std::vector<double*>& wanted) {
  const LinearSystem sys = linearize(terms, wanted);
  int n_wanted = 0;
  for (double* x : wanted) n_wanted += sys.blocks[sys.indexOf(x)].tangentSize();
  // Landmarks (each in its own reprojection terms: a block-diagonal part of
  // H) are eliminated first, block by block; then the other variables by a
  // Cholesky factorization (the window's information is positive definite:
  // the prior fixes the gauge). The wanted blocks come first in the system.
  std::vector<int> pose_like;
  std::vector<std::pair<int, int>> landmarks;  // offset, size in sys
  for (std::size_t i = 0; i < sys.blocks.size(); ++i) {
    const int size = sys.blocks[i].tangentSize();
    if (sys.blocks[i].landmark && sys.offsets[i] >= n_wanted) {
      landmarks.emplace_back(sys.offsets[i], size);
    } else {
      for (int k = 0; k < size; ++k) pose_like.push_back(sys.offsets[i] + k);
    }
  }
  const int n_p = static_cast<int>(pose_like.size());
  MatX H_pp(n_p, n_p);
  for (int a = 0; a < n_p; ++a)
    for (int b = 0; b < n_p; ++b) H_pp(a, b) = sys.H(pose_like[a], pose_like[b]);
  for (const auto& [offset, size] : landmarks) {
    MatX H_pl(n_p, size);
    for (int a = 0; a < n_p; ++a)
      for (int b = 0; b < size; ++b) H_pl(a, b) = sys.H(pose_like[a], offset + b);
    H_pp -= H_pl * symmetricPseudoInverse(sys.H.block(offset, offset, size, size), 1e-12) * H_pl.transpose();
  }
  // The wanted blocks are the first n_wanted of pose_like.
  const int n_r = n_p - n_wanted;
  MatX H_w = H_pp.topLeftCorner(n_wanted, n_wanted);
  if (n_r > 0) {
    const Eigen::LLT<MatX> llt(H_pp.bottomRightCorner(n_r, n_r));
    if (llt.info() == Eigen::Success) {
      const MatX X = llt.solve(H_pp.bottomLeftCorner(n_r, n_wanted));
      H_w -= H_pp.topRightCorner(n_wanted, n_r) * X;
    } else {
      MatX H_kept;
      VecX g_kept;
      MatX reordered(n_p, n_p);
      reordered << H_pp.bottomRightCorner(n_r, n_r), H_pp.bottomLeftCorner(n_r, n_wanted),
          H_pp.topRightCorner(n_wanted, n_r), H_pp.topLeftCorner(n_wanted, n_wanted);
      schurComplement(reordered, VecX::Zero(n_p), n_r, &H_kept, &g_kept);
      H_w = H_kept;
    }
  }
  return symmetricPseudoInverse(H_w, 1e-14);
}

}  // namespace skidvio::ba
