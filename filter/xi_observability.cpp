#include "filter/xi_observability.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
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

Vec2 denoisedTrackSpeeds(const Xi& xi, double o_l, double o_r, double w_z) {
  const double dY = xi(XiIndex::Y_l) - xi(XiIndex::Y_r);
  const double a_l = xi(XiIndex::alpha_l), a_r = xi(XiIndex::alpha_r);
  const double s = 0.5 * (o_l + o_r);
  const double d = (w_z * dY - (a_r - a_l) * s) / (a_l + a_r);
  return Vec2(s - d, s + d);
}

Mat5 xiObservabilityNoiseGram(const Xi& xi, double var_mean_speed, double var_w_z) {
  // D is linear in (o_l, o_r, w) and the denoised speeds are linear in (s, w),
  // so the error of D is dD/ds n_s + dD/dw n_w exactly.
  const Mat3x5 A_l = xiObservabilityRows(xi, 1.0, 0.0, 0.0);
  const Mat3x5 A_r = xiObservabilityRows(xi, 0.0, 1.0, 0.0);
  const Mat3x5 A_w = xiObservabilityRows(xi, 0.0, 0.0, 1.0);
  const Vec2 d_o_d_s = denoisedTrackSpeeds(xi, 1.0, 1.0, 0.0);
  const Vec2 d_o_d_w = denoisedTrackSpeeds(xi, 0.0, 0.0, 1.0);
  const Mat3x5 d_D_d_s = d_o_d_s(0) * A_l + d_o_d_s(1) * A_r;
  const Mat3x5 d_D_d_w = A_w + d_o_d_w(0) * A_l + d_o_d_w(1) * A_r;
  return var_mean_speed * d_D_d_s.transpose() * d_D_d_s + var_w_z * d_D_d_w.transpose() * d_D_d_w;
}

XiObservability xiObservabilityFromGram(const Mat5& gram, const Mat5& noise_gram, double min_excitation) {
  XiObservability out;
  if (!(noise_gram.trace() > 0.0)) return out;  // no samples
  Eigen::GeneralizedSelfAdjointEigenSolver<Mat5> eig(gram, noise_gram, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return out;
  out.excitations = eig.eigenvalues().cwiseMax(0.0);  // ascending
  out.excitation = out.excitations(0);
  out.rank = 0;
  for (int i = 0; i < 5; ++i) out.rank += out.excitations(i) >= min_excitation ? 1 : 0;
  out.degenerate = out.rank < 5;
  return out;
}

XiObservabilityWindow::XiObservabilityWindow(double window_s, double min_excitation,
                                             const XiObservabilityNoise& noise, double block_s)
    : window_ns_(fromSeconds(window_s)),
      min_excitation_(min_excitation),
      noise_(noise),
      block_ns_(fromSeconds(block_s)) {}

void XiObservabilityWindow::add(TimeNs t_ns, const Xi& xi, double o_l, double o_r, double w_z) {
  if (block_start_ns_ < 0) block_start_ns_ = t_ns;
  sum_o_l_ += o_l;
  sum_o_r_ += o_r;
  sum_w_z_ += w_z;
  ++block_count_;
  if (t_ns - block_start_ns_ < block_ns_) return;
  const double n = static_cast<double>(block_count_);
  // The block's duration: from the previous block's last sample, or for the
  // first block n spacings of its own samples.
  const double duration_s = last_sample_ns_ >= 0 ? toSeconds(t_ns - last_sample_ns_)
                                                 : toSeconds(t_ns - block_start_ns_) * n / std::max(1.0, n - 1.0);
  const double o_l_mean = sum_o_l_ / n, o_r_mean = sum_o_r_ / n, w_mean = sum_w_z_ / n;
  const Vec2 o = denoisedTrackSpeeds(xi, o_l_mean, o_r_mean, w_mean);
  const Mat3x5 D = xiObservabilityRows(xi, o(0), o(1), w_mean);
  // Means over the block of white noise: variance density^2 / duration; the
  // mean speed averages two independent tracks.
  const double var_s = 0.5 * noise_.wheel_speed_density * noise_.wheel_speed_density / duration_s;
  const double var_w = noise_.yaw_rate_density * noise_.yaw_rate_density / duration_s;
  samples_.push_back({t_ns, D.transpose() * D, xiObservabilityNoiseGram(xi, var_s, var_w)});
  // A vector, oldest first, trimmed at the front: a few dozen blocks, and no
  // allocation once its capacity is reached (a deque allocated a chunk per block).
  const auto first_kept = std::find_if(samples_.begin(), samples_.end(),
                                       [&](const Sample& s) { return s.t_ns >= t_ns - window_ns_; });
  samples_.erase(samples_.begin(), first_kept);
  last_sample_ns_ = t_ns;
  block_start_ns_ = -1;
  block_count_ = 0;
  sum_o_l_ = sum_o_r_ = sum_w_z_ = 0.0;
}

XiObservability XiObservabilityWindow::evaluate() const {
  Mat5 gram = Mat5::Zero(), noise_gram = Mat5::Zero();
  for (const Sample& s : samples_) {
    gram += s.gram;
    noise_gram += s.noise_gram;
  }
  return xiObservabilityFromGram(gram, noise_gram, min_excitation_);
}

}  // namespace skidvio
