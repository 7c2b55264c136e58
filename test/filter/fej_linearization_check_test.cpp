#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "core/so3.h"
#include "filter/fej_linearization_check.h"
#include "filter/msckf_feature_jacobian.h"
#include "msckf_test_scene.h"

using namespace skidvio;

namespace {

constexpr double kPixel = 1.0 / 380.0;  // one pixel at f = 380 px, normalized units

// A spin in place: the camera on a 0.25 m circle, 3 deg between clones, and a
// feature 1.2 m ahead (short seed 15 at 16.7 s).
struct SpinScene {
  std::vector<CloneObservation> obs;
  std::vector<Pose> T_G_I;
  Pose T_I_C = test::forwardCameraExtrinsics();
  Vec3 p_G_f;
};

SpinScene spinScene() {
  SpinScene s;
  for (int k = 0; k < 12; ++k) {
    const Mat3 R = Exp(Vec3(0.0, 0.0, 0.0524 * k));
    s.T_G_I.emplace_back(R, R * Vec3(0.25, 0.0, 0.2));
  }
  s.p_G_f = (s.T_G_I[5] * s.T_I_C) * Vec3(0.1, 0.05, 1.2);
  for (const Pose& T : s.T_G_I) s.obs.push_back({T, projectIntoClone(T, s.T_I_C, s.p_G_f)});
  return s;
}

}  // namespace

TEST_CASE("FEJ discrepancy is zero when the first estimates are the current poses", "[fej]") {
  const SpinScene s = spinScene();
  CHECK(fejProjectionDiscrepancy(s.obs, s.T_G_I, s.T_I_C, s.p_G_f, 0) < 1e-12);
}

TEST_CASE("FEJ discrepancy ignores a rigid motion of the whole window", "[fej]") {
  // The whole window 13 cm and 1 deg of yaw away: the same geometry, the feature moves with it.
  const SpinScene s = spinScene();
  const Pose T_shift(Exp(Vec3(0.0, 0.0, 0.0175)), Vec3(0.03, -0.124, -0.008));
  std::vector<Pose> fej;
  for (const Pose& T : s.T_G_I) fej.push_back(T_shift * T);
  for (const int anchor : {0, 5, 11}) CHECK(fejProjectionDiscrepancy(s.obs, fej, s.T_I_C, s.p_G_f, anchor) < 1e-9);
}

TEST_CASE("FEJ discrepancy sees clones corrected after cloning while others were not", "[fej]") {
  // Seed 15: the four oldest clones had moved 4-12 cm since they were cloned, the others not.
  const SpinScene s = spinScene();
  std::vector<Pose> fej = s.T_G_I;
  const double dy[4] = {-0.124, -0.105, -0.060, -0.045};
  for (int k = 0; k < 4; ++k) fej[static_cast<std::size_t>(k)].p -= Vec3(0.0, dy[k], 0.0);
  const double d = fejProjectionDiscrepancy(s.obs, fej, s.T_I_C, s.p_G_f, 11);
  CHECK(d > 10.0 * kPixel);
  // A millimetre of the same pattern stays well below the pixel noise.
  std::vector<Pose> small = s.T_G_I;
  for (int k = 0; k < 4; ++k) small[static_cast<std::size_t>(k)].p -= Vec3(0.0, dy[k] / 124.0, 0.0);
  CHECK(fejProjectionDiscrepancy(s.obs, small, s.T_I_C, s.p_G_f, 11) < 0.5 * kPixel);
}

TEST_CASE("FEJ discrepancy rejects bad sizes and anchors", "[fej]") {
  const SpinScene s = spinScene();
  std::vector<Pose> fej = s.T_G_I;
  fej.pop_back();
  CHECK_THROWS_AS(fejProjectionDiscrepancy(s.obs, fej, s.T_I_C, s.p_G_f, 0), std::invalid_argument);
  CHECK_THROWS_AS(fejProjectionDiscrepancy(s.obs, s.T_G_I, s.T_I_C, s.p_G_f, 12), std::invalid_argument);
}
