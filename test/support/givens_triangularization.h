#pragma once
/// Givens QR used by both the nullspace projection and the measurement
/// compression of the MSCKF (docs/msckf_update.md): rotations of adjacent
/// rows zero A below its diagonal, column by column from the bottom up, and
/// are applied to the rows of the matrices that travel with A.
#include "core/types.h"

namespace skidvio {

/// A <- Q^T A (upper triangular, exact zeros below the diagonal), and
/// carried <- Q^T carried (when not null), r <- Q^T r. Entries of A already
/// zero are skipped, so sparse stacks are cheap. Needs A.rows() == r.rows()
/// (and == carried->rows()).
void givensTriangularizeInPlace(MatX& A, MatX* carried, VecX& r);

}  // namespace skidvio
