#pragma once
/// The essential matrices of five point pairs (Nister's minimal problem),
/// solved as Stewenius, Engels and Nister do ("Recent developments on direct
/// relative orientation", 2006): E in the 4-dimensional null space of the
/// pairs' epipolar constraints, the ten cubic constraints det(E) = 0 and
/// 2 E E^T E - tr(E E^T) E = 0 reduced by Gauss-Jordan elimination, and the
/// solutions read off the eigenvectors of the 10 x 10 action matrix.
/// Fixed-size Eigen throughout: nothing allocates (issue 21).
#include <array>

#include "core/types.h"

namespace skidvio {

/// Up to ten essential matrices E with b_i^T E a_i = 0, for pairs (a_i, b_i)
/// of normalized coordinates [x/z, y/z] of one camera at two times (a the
/// earlier). Returns how many of `E` it filled: 0 for a degenerate sample.
/// Each E is scaled to unit Frobenius norm.
int fivePointEssential(const std::array<Vec2, 5>& a, const std::array<Vec2, 5>& b, std::array<Mat3, 10>& E);

}  // namespace skidvio
