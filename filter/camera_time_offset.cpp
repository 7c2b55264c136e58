#include "filter/camera_time_offset.h"

namespace skidvio {

Vec6 captureTimeJacobian(const Vec3& w_I, const Vec3& v_G_I) {
  Vec6 J;
  J << w_I, v_G_I;  // R(t + dt) = R Exp(w_I dt), p(t + dt) = p + v_G_I dt
  return J;
}

void addKeyTimeColumn(const State& state, MatX& H, std::vector<StateBlock>& blocks) {
  if (!state.hasCameraTimeOffset()) return;
  // The clones of H's blocks whose key carries t_d; visited twice (does any,
  // then the sums) so that the new column is summed in place, with no
  // temporary (issue 21).
  auto forEachKeyedClone = [&](const auto& f) {
    int col = 0;
    for (const StateBlock& b : blocks) {
      for (const auto& kv : state.clones()) {
        const Clone& c = kv.second;
        if (c.offset == b.offset && b.size == StateLayout::kCloneDim && !c.d_capture_d_time_offset.isZero(0.0))
          f(col, c.d_capture_d_time_offset);
      }
      col += b.size;
    }
  };
  bool any = false;
  forEachKeyedClone([&](int, const Vec6&) { any = true; });
  if (!any) return;
  const Eigen::Index t_col = H.cols();
  H.conservativeResize(Eigen::NoChange, t_col + 1);
  H.col(t_col).setZero();
  forEachKeyedClone([&](int col, const Vec6& J) {
    H.col(t_col).noalias() -= H.middleCols<StateLayout::kCloneDim>(col) * J;
  });
  blocks.push_back(state.cameraTimeOffsetBlock());
}

}  // namespace skidvio
