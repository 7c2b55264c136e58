#pragma once
/// QR compression of a tall stacked measurement (DESIGN.md section 8;
/// docs/msckf_update.md), after OpenVINS UpdaterHelper::measurement_compress_inplace.
///
/// For r ~= H dx + n with H m x d, m > d, and isotropic noise sigma^2 I: with
/// Q^T H = [T; 0] (T upper triangular d x d), the update with (T, Q1^T r) and
/// noise sigma^2 I_d is identical to the one with (H, r) — H^T H and H^T r are
/// unchanged — but costs d rows instead of m. The bottom rows of Q^T r carry no
/// information about dx and are dropped. Whiten first if the noise is not isotropic.
#include "core/types.h"

namespace skidvio {

/// Compresses in place with one Householder QR of [H r] (Eigen's blocked
/// HouseholderQR: for the 11-clone, 40-feature stack, about 760 x 67, it is
/// 2-3x faster than row-by-row Givens rotations, docs/msckf_update.md). When H
/// has more rows than columns, on return H is the d x d upper-triangular factor
/// (exact zeros below the diagonal) and r its d transformed entries; otherwise
/// H and r are left unchanged.
/// Throws std::invalid_argument when r.size() != H.rows().
void compressMeasurementInPlace(MatX& H, VecX& r);

/// The same compression of a stacked [H r] (m x (d + 1), m > d; e.g. a block of
/// a preallocated workspace, so that the caller's hot loop does not allocate):
/// on return T is d x d upper triangular and r_c has d entries, with
/// T^T T = H^T H and T^T r_c = H^T r. H_r is overwritten (by the factorization).
/// Throws std::invalid_argument when H_r has no more rows than H has columns.
void compressStackedInPlace(Eigen::Ref<MatX> H_r, MatX* T, VecX* r_c);

}  // namespace skidvio
