#pragma once
/// Local identifiability of the kinematic parameters xi from the motion
/// (paper Sec. Observability, lemma 2, eq. obser_matrix_5icr_stereo;
/// DESIGN.md section 9).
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
/// constant, or o_l stays proportional to o_r. Columns have different units,
/// so rank and conditioning are judged after scaling each column of O_c to
/// unit norm (the result is then independent of units).
#include <deque>

#include "core/icr_model.h"

namespace skidvio {

using Mat3x5 = Eigen::Matrix<double, 3, 5>;

/// D(t) of the paper for wheel speeds o_l, o_r (m/s), the yaw rate w of O
/// (rad/s, from the gyro) and the current xi.
Mat3x5 xiObservabilityRows(const Xi& xi, double o_l, double o_r, double w_z);

struct XiObservability {
  int rank = 0;                          ///< singular values above rank_tolerance * largest
  double smallest_singular_value = 0.0;  ///< of the column-scaled O_c, relative to the largest
  Vec5 singular_values = Vec5::Zero();   ///< of the column-scaled O_c, descending, relative to the largest
  bool degenerate = true;                ///< rank < 5
};

/// Rank and conditioning from the Gram matrix O_c^T O_c = sum_t D(t)^T D(t).
XiObservability xiObservabilityFromGram(const Mat5& gram, double rank_tolerance);

/// The paper's observability matrix over a sliding time window of the robot's
/// recent motion; the filter asks it each keyframe whether xi is identifiable.
/// The paper's lemma is noise-free: with raw 100 Hz encoder noise a constant
/// arc looks like varying motion and O_c is always of full rank. So samples
/// are averaged over blocks of block_s (default 0.5 s) and each block adds
/// one D(t). Memory is bounded by window_s / block_s.
class XiObservabilityWindow {
 public:
  /// window_s: how much recent motion counts; rank_tolerance: relative
  /// singular value below which a direction counts as unobservable.
  XiObservabilityWindow(double window_s, double rank_tolerance, double block_s = 0.5);

  /// One instant of motion (samples must come in time order); xi is the
  /// value at the end of the block.
  void add(TimeNs t_ns, const Xi& xi, double o_l, double o_r, double w_z);

  XiObservability evaluate() const;

  /// Blocks in the window.
  int size() const { return static_cast<int>(samples_.size()); }

 private:
  struct Sample {
    TimeNs t_ns;
    Mat5 gram;  ///< D^T D of that instant
  };
  TimeNs window_ns_;
  double rank_tolerance_;
  TimeNs block_ns_;
  std::deque<Sample> samples_;
  // The block being averaged.
  TimeNs block_start_ns_ = -1;
  int block_count_ = 0;
  double sum_o_l_ = 0.0, sum_o_r_ = 0.0, sum_w_z_ = 0.0;
};

}  // namespace skidvio
