#include "filter/xi_observability.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace skidvio {

Mat3x5 xiObservabilityRows(const Xi& xi, double o_l, double o_r, double w_z) {
  const double dY = xi(XiIndex::Y_l) - xi(XiIndex::Y_r);
  const double beta_l = xi(XiIndex::alpha_l) / dY;
  Mat3x5 D = Mat3x5::Zero();
  D(0, 0) = -w_z;
  D(0, 1) = -beta_l * o_l;
  D(0, 3) = -dY * o_l;
  D(1, 2) = w_z;
  D(2, 3) = o_l;
  D(2, 4) = -o_r;
  return D;
}

XiObservability xiObservabilityFromGram(const Mat5& gram, double rank_tolerance) {
  XiObservability out;
  const Vec5 diag = gram.diagonal();
  // A column that is identically zero (e.g. w = 0 throughout) is unobservable outright.
  Vec5 scale;
  for (int i = 0; i < 5; ++i) scale(i) = diag(i) > 0.0 ? 1.0 / std::sqrt(diag(i)) : 0.0;
  const Mat5 scaled = scale.asDiagonal() * gram * scale.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Mat5> eig(scaled, Eigen::EigenvaluesOnly);
  // Singular values of the column-scaled O_c are the square roots of these eigenvalues.
  Vec5 sv;
  for (int i = 0; i < 5; ++i) sv(i) = std::sqrt(std::max(0.0, eig.eigenvalues()(4 - i)));
  if (sv(0) > 0.0) sv /= sv(0);
  out.singular_values = sv;
  out.smallest_singular_value = sv(4);
  out.rank = 0;
  for (int i = 0; i < 5; ++i) out.rank += sv(i) > rank_tolerance ? 1 : 0;
  out.degenerate = out.rank < 5;
  return out;
}

XiObservabilityWindow::XiObservabilityWindow(double window_s, double rank_tolerance, double block_s)
    : window_ns_(fromSeconds(window_s)), rank_tolerance_(rank_tolerance), block_ns_(fromSeconds(block_s)) {}

void XiObservabilityWindow::add(TimeNs t_ns, const Xi& xi, double o_l, double o_r, double w_z) {
  if (block_start_ns_ < 0) block_start_ns_ = t_ns;
  sum_o_l_ += o_l;
  sum_o_r_ += o_r;
  sum_w_z_ += w_z;
  ++block_count_;
  if (t_ns - block_start_ns_ < block_ns_) return;
  const double n = static_cast<double>(block_count_);
  const Mat3x5 D = xiObservabilityRows(xi, sum_o_l_ / n, sum_o_r_ / n, sum_w_z_ / n);
  samples_.push_back({t_ns, D.transpose() * D});
  while (!samples_.empty() && samples_.front().t_ns < t_ns - window_ns_) samples_.pop_front();
  block_start_ns_ = -1;
  block_count_ = 0;
  sum_o_l_ = sum_o_r_ = sum_w_z_ = 0.0;
}

XiObservability XiObservabilityWindow::evaluate() const {
  Mat5 gram = Mat5::Zero();
  for (const Sample& s : samples_) gram += s.gram;
  return xiObservabilityFromGram(gram, rank_tolerance_);
}

}  // namespace skidvio
