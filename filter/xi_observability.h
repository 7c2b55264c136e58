#pragma once
/// Local identifiability of the kinematic parameters xi from the motion
/// (paper Sec. Observability, lemma 2, eq. obser_matrix_5icr_stereo;
/// DESIGN.md section 9; docs/odometry_constraint.md "Degeneracy flag").
///
/// With camera + IMU + wheels, each instant t gives three constraints on
/// xi_bar = [Y_l, dY, X_v, beta_l, beta_r] (beta = alpha / dY), whose
/// Jacobian D(t) stacks into the observability matrix O_c:
///
///   D(t) = [ -w   -beta_l o_l   0   -dY o_l    0   ]
///          [  0    0            w    0         0   ]
///          [  0    0            0    o_l     -o_r  ]
///
/// xi is identifiable over a window when O_c has full column rank (5). It is
/// not when one wheel speed stays zero, w stays zero, o_l, o_r and w are all
/// constant, or o_l stays proportional to o_r.
///
/// The lemma is noise-free; with noisy sensors O_c always has full rank. So
/// the window judges each direction of xi_bar by its signal-to-noise ratio:
/// the generalized eigenvalues of (O_c^T O_c, N), N = E[noise^T noise] the
/// Gram matrix the sensor noise alone puts into O_c. A direction that the
/// motion does not excite has an eigenvalue near 1 (noise only); an excited
/// one 1 + (signal energy / noise energy). The eigenvalues do not change under
/// any invertible reparameterisation of xi (xi, xi_bar, other units), unlike
/// singular values of a column-scaled O_c. To keep the noise small, D is
/// evaluated at denoised track speeds: the measured mean speed, with the
/// differential that makes the ICR model turn at the gyro's yaw rate
/// (denoisedTrackSpeeds), as the odometry update's xi Jacobian does.
#include <vector>

#include "core/icr_model.h"

namespace skidvio {

using Mat3x5 = Eigen::Matrix<double, 3, 5>;

/// D(t) of the paper for wheel speeds o_l, o_r (m/s), the yaw rate w of O
/// (rad/s, from the gyro) and the current xi.
Mat3x5 xiObservabilityRows(const Xi& xi, double o_l, double o_r, double w_z);

/// Track speeds [o_l, o_r] (m/s) with the mean (o_l + o_r) / 2 of the
/// measured ones and the differential for which the ICR model with xi turns
/// at w_z (rad/s): o_l - d, o_r + d with
/// w_z = (-alpha_l (s - d) + alpha_r (s + d)) / dY, s = (o_l + o_r) / 2.
Vec2 denoisedTrackSpeeds(const Xi& xi, double o_l, double o_r, double w_z);

/// E[N^T N] for N the error of D at denoisedTrackSpeeds when the mean track
/// speed has variance var_mean_speed (m^2/s^2) and w_z has variance var_w_z
/// (rad^2/s^2), independent. Exact: D is linear in the speeds and w_z.
/// Positive definite for alpha_l, alpha_r > 0.
Mat5 xiObservabilityNoiseGram(const Xi& xi, double var_mean_speed, double var_w_z);

/// White-noise densities of the inputs (continuous time, per sqrt(Hz)).
struct XiObservabilityNoise {
  double wheel_speed_density = 5e-3;  ///< each track speed, m/s/sqrt(Hz)
  double yaw_rate_density = 1.2217e-4;  ///< gyro, rad/s/sqrt(Hz)
};

struct XiObservability {
  /// Directions of xi_bar whose excitation is at least min_excitation.
  int rank = 0;
  /// The smallest generalized eigenvalue of (O_c^T O_c, N): signal plus noise
  /// energy over noise energy of the least excited direction (~1: noise only).
  double excitation = 0.0;
  Vec5 excitations = Vec5::Zero();  ///< all five, ascending
  bool degenerate = true;           ///< rank < 5
};

/// Rank and excitation from the Gram matrix O_c^T O_c = sum_t D(t)^T D(t) and
/// the noise Gram matrix of the same samples (positive definite).
XiObservability xiObservabilityFromGram(const Mat5& gram, const Mat5& noise_gram, double min_excitation);

/// The paper's observability matrix over a sliding time window of the robot's
/// recent motion; the filter asks it each keyframe whether xi is identifiable.
/// Samples are averaged over blocks of block_s (default 0.5 s) and each block
/// adds one D(t) at the denoised speeds and its noise Gram matrix (the block
/// means have variances density^2 / duration). Memory is bounded by
/// window_s / block_s.
class XiObservabilityWindow {
 public:
  /// window_s: how much recent motion counts; min_excitation: generalized
  /// eigenvalue (signal-plus-noise over noise energy) below which a direction
  /// counts as unobservable.
  XiObservabilityWindow(double window_s, double min_excitation, const XiObservabilityNoise& noise,
                        double block_s = 0.5);

  /// One instant of motion (samples must come in time order); xi is the
  /// value at the end of the block.
  void add(TimeNs t_ns, const Xi& xi, double o_l, double o_r, double w_z);

  XiObservability evaluate() const;

  /// Blocks in the window.
  int size() const { return static_cast<int>(samples_.size()); }

 private:
  struct Sample {
    TimeNs t_ns;
    Mat5 gram;        ///< D^T D of the block
    Mat5 noise_gram;  ///< E[N^T N] of the block
  };
  TimeNs window_ns_;
  double min_excitation_;
  XiObservabilityNoise noise_;
  TimeNs block_ns_;
  std::vector<Sample> samples_;  ///< oldest first
  // The block being averaged.
  TimeNs block_start_ns_ = -1;  ///< first sample of the block
  TimeNs last_sample_ns_ = -1;  ///< last sample of the previous block (-1: none)
  int block_count_ = 0;
  double sum_o_l_ = 0.0, sum_o_r_ = 0.0, sum_w_z_ = 0.0;
};

}  // namespace skidvio
