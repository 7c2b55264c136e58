#pragma once
/// Is a feature's first-estimate linearization point still valid? (docs/msckf_update.md
/// "FEJ validity"). With FEJ the MSCKF Jacobians of a track are evaluated at the
/// clones' first estimates while the residual uses the current ones. When some
/// clones were corrected a lot after they were cloned (e.g. a first visual update
/// after a stretch of dead reckoning), the relative geometry of the FEJ poses is
/// no longer the geometry of the track: on short seed 15 (VIO alone, spin in place)
/// four clones had moved 4-12 cm since cloning, others not at all, for a feature at
/// 1.2 m seen over a 0.12 m baseline; the FEJ Jacobian then described a different
/// parallax and the update collapsed the position sigma 0.114 -> 0.062 m with a
/// 0.31 m error.
#include <vector>

#include "core/pose.h"
#include "filter/triangulation.h"

namespace skidvio {

/// Largest distance, in normalized image units (pixels / f), between where the
/// feature projects in each view at the current clone poses and where it
/// projects at the first-estimate poses, with the feature carried along with the
/// anchor clone (p_A_f kept, so the anchor view agrees by construction):
///
///     max_k | h(T_G_Ik_fej, p_G_f_fej) - h(T_G_Ik, p_G_f) |,
///     p_G_f_fej = T_G_A_fej T_G_A^-1 p_G_f   (A = anchor camera).
///
/// This is the error of the measurement model at the point where the Jacobians
/// are taken, relative to the model at the current estimate; compare it with the
/// pixel noise. `observations[k].T_G_I` are the current poses, `T_G_I_fej[k]` the
/// first estimates (same size). Infinite when a view has the point behind it.
double fejProjectionDiscrepancy(const std::vector<CloneObservation>& observations,
                                const std::vector<Pose>& T_G_I_fej, const Pose& T_I_C, const Vec3& p_G_f,
                                int anchor_index);

}  // namespace skidvio
