#pragma once
/// Storage for matrices whose size changes from call to call (one per
/// feature track, per window length) in a path that must not allocate once
/// warm (issue 21). An Eigen MatX frees and reallocates on every size change;
/// a MatrixBuffer keeps the largest storage asked of it and hands out a
/// contiguous, aligned Map of the size asked, laid out exactly as a fresh
/// matrix of that size (outer stride = rows), so the arithmetic on it is the
/// same as on one. A view is valid until the next view() of the same buffer.
#include "core/types.h"

namespace skidvio {

class MatrixBuffer {
 public:
  /// A rows x cols view (Plain: the matrix type it stands for, e.g. a
  /// Dynamic x 4 matrix whose decompositions need no heap of their own).
  template <typename Plain = MatX>
  Eigen::Map<Plain, Eigen::Aligned16> view(Eigen::Index rows, Eigen::Index cols = Plain::ColsAtCompileTime) {
    if (storage_.size() < rows * cols) storage_.resize(rows * cols);  // grows once per new largest size
    return Eigen::Map<Plain, Eigen::Aligned16>(storage_.data(), rows, cols);
  }

  /// Takes storage for `size` entries now (a path that must not allocate
  /// later, when a largest size first comes).
  void reserve(Eigen::Index size) {
    if (storage_.size() < size) storage_.resize(size);
  }

 private:
  VecX storage_;
};

}  // namespace skidvio
