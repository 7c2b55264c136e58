#pragma once
/// Left-nullspace projection of a feature's linearized measurement
/// (DESIGN.md section 8; docs/msckf_update.md), after OpenVINS
/// UpdaterHelper::nullspace_project_inplace.
///
/// r ~= H_x dx + H_f dp_f + n has the feature error dp_f in it. With an
/// orthogonal Q such that Q^T H_f = [R_f; 0] (R_f upper triangular, c x c),
/// the bottom rows N^T of Q^T span the left nullspace of H_f (N^T H_f = 0,
/// N^T N = I), and N^T r ~= N^T H_x dx + N^T n no longer depends on dp_f. With
/// isotropic noise sigma^2 I, N^T n is again sigma^2 I: no whitening needed.
#include "core/types.h"

namespace skidvio {

/// Applies Q^T in place with Givens rotations, without forming Q or N:
/// on return H_f holds Q^T H_f (upper triangular top c rows, zeros below; the
/// caller may inspect or discard it), and H_x and r are replaced by their
/// projected bottom (m - c) rows N^T H_x, N^T r, where m = rows, c = H_f.cols().
/// Throws std::invalid_argument when the row counts differ or m <= c.
void nullspaceProjectInPlace(MatX& H_f, MatX& H_x, VecX& r);

}  // namespace skidvio
