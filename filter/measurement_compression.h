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

/// Compresses in place with Givens rotations (skipping entries that are already
/// zero, so sparse stacked Jacobians are cheap). When H has more rows than
/// columns, on return H is the d x d upper-triangular factor and r its d
/// transformed entries; otherwise H and r are left unchanged.
/// Throws std::invalid_argument when r.size() != H.rows().
void compressMeasurementInPlace(MatX& H, VecX& r);

}  // namespace skidvio
