#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <random>

#include "core/so3.h"
#include "filter/chi_square.h"
#include "filter/clone_relinearization.h"
#include "filter/msckf_feature_jacobian.h"
#include "filter/msckf_updater.h"
#include "support/nullspace_projection.h"
#include "msckf_test_scene.h"

using namespace skidvio;

namespace {

constexpr double kFocalPx = 400.0;

struct Scene {
  std::unique_ptr<State> state;
  std::vector<FeatureTrack> tracks;
  Pose T_I_C = test::forwardCameraExtrinsics();
  /// The odometer frame 0.3 m under the IMU: the clones' ground is z ~ 0.
  Pose T_I_O = Pose(Mat3::Identity(), Vec3(-0.05, 0.0, -0.3));
};

// A point on the ground plane of the last clone of `seen` (z = 0 in its O),
// 2-8 m ahead, seen by every clone with some parallax.
Vec3 groundPoint(std::mt19937& rng, const std::vector<Pose>& seen, const Pose& T_I_C, const Pose& T_I_O,
                 double height_m = 0.0) {
  std::uniform_real_distribution<double> ahead(2.0, 8.0), side(-0.6, 0.6);
  for (;;) {
    const double x = ahead(rng);
    const Vec3 p_G_f = (seen.back() * T_I_O) * Vec3(x, side(rng) * x, height_m);
    if (test::visibleInAll(seen, T_I_C, p_G_f) && test::parallax(seen, T_I_C, p_G_f) >= 0.03) return p_G_f;
  }
}

// A state with `clones` clones on a robot-like path and `features` tracks
// (1 px noise), each seen by a random contiguous run of at least 3 clones.
// The clones are made at poses perturbed by `fej_offset` and then moved back
// to the true path, so their first estimates differ from the current ones.
// With `ground_features`, that many more tracks of points on the ground, every
// second one raised by `raised_m`.
// With ground_offset_sigma_m > 0 the state estimates the ground offset (stateWithClones).
Scene makeScene(std::mt19937& rng, int clones, int features, double fej_offset, int ground_features = 0,
                double raised_m = 0.0, double ground_offset_sigma_m = 0.0) {
  std::normal_distribution<double> n(0.0, 1.0);
  const std::vector<Pose> T_G_I = test::cloneWindow(rng, clones, 0.3);
  Scene scene;
  std::vector<Pose> T_G_I_perturbed;
  for (const Pose& T : T_G_I) {
    T_G_I_perturbed.push_back(boxplus(T, fej_offset * Vec6(n(rng), n(rng), n(rng), n(rng), n(rng), n(rng))));
  }
  std::vector<TimeNs> times;
  scene.state = std::make_unique<State>(test::stateWithClones(T_G_I_perturbed, &times, ground_offset_sigma_m));
  // Current clone estimates back on the true path; first estimates stay perturbed.
  VecX dx = VecX::Zero(scene.state->dim());
  for (int k = 0; k < clones; ++k) {
    const Clone& c = scene.state->clone(times[static_cast<std::size_t>(k)]);
    dx.segment<6>(c.offset) = boxminus(T_G_I[static_cast<std::size_t>(k)], c.T_G_I);
  }
  scene.state->boxplusInPlace(dx);
  std::uniform_int_distribution<int> first(0, clones - 3);
  for (int i = 0; i < features + ground_features; ++i) {
    const int k0 = first(rng);
    std::uniform_int_distribution<int> last(k0 + 2, clones - 1);
    const int k1 = last(rng);
    const std::vector<Pose> seen(T_G_I.begin() + k0, T_G_I.begin() + k1 + 1);
    const Vec3 p_G_f = i < features ? test::visiblePoint(rng, seen, scene.T_I_C, 2.0, 15.0)
                                    : groundPoint(rng, seen, scene.T_I_C, scene.T_I_O, (i - features) % 2 ? raised_m : 0.0);
    FeatureTrack track;
    track.id = i;
    for (const CloneObservation& o : test::observe(seen, scene.T_I_C, p_G_f, &rng, 1.0 / kFocalPx)) {
      track.xy.push_back(o.xy);
    }
    track.clone_times.assign(times.begin() + k0, times.begin() + k1 + 1);
    scene.tracks.push_back(track);
  }
  return scene;
}

// The update by definition: every track that triangulates (and, with `gate`,
// passes the chi-square test on its dense projected S = H_o P H_o^T + sigma^2 I;
// the count of those that fail goes to `gated`), its nullspace-projected rows
// stacked over all clones, no compression, one dense-S EKF update.
// Jacobians at the first estimates when use_fej, else at the current ones.
// With options.ground.enabled, ground points get their ground row (groundRow)
// before the projection, and lose it again when it fails the gate.
// Returns the number of tracks used.
int referenceUpdate(State& state, const std::vector<FeatureTrack>& tracks, const Pose& T_I_C, const Pose& T_I_O,
                    const MsckfOptions& options, bool use_fej, bool gate = false, int* gated = nullptr,
                    int* ground_rows = nullptr) {
  const double sigma = options.pixel_sigma / kFocalPx;
  std::vector<StateBlock> blocks;
  std::map<TimeNs, int> column_of;
  int cols = 0;
  for (const auto& [t, clone] : state.clones()) {
    blocks.push_back(clone.block());
    column_of[t] = cols;
    cols += 6;
  }
  // The ground offset, when estimated, in one more column: the ground rows' entry.
  const bool offset = options.ground.enabled && state.hasGroundOffset();
  if (offset) {
    blocks.push_back(state.groundOffsetBlock());
    ++cols;
  }
  std::vector<MatX> H_rows;
  std::vector<VecX> r_rows;
  int rows = 0;
  for (const FeatureTrack& track : tracks) {
    std::vector<CloneObservation> obs;
    std::vector<Pose> fej;
    for (std::size_t i = 0; i < track.clone_times.size(); ++i) {
      const Clone& c = state.clone(track.clone_times[i]);
      obs.push_back({c.T_G_I, track.xy[i]});
      fej.push_back(c.T_G_I_fej);
    }
    const TriangulationResult tri = triangulateFeature(obs, T_I_C, options.triangulation);
    if (!tri.ok()) continue;
    FeatureJacobian fj;
    REQUIRE(computeFeatureJacobian(obs, T_I_C, tri.p_G_f, &fj, use_fej ? &fej : nullptr));
    GroundRow ground;
    if (options.ground.enabled &&
        groundRow(obs, use_fej ? &fej : nullptr, T_I_O, state.groundOffset(), tri.p_G_f, options.ground, sigma, &ground)) {
      appendGroundRow(ground, &fj);
    }
    // The projected rows over all clones, and whether they pass the dense gate.
    const auto project = [&](MatX& H, VecX& r_o) {
      const MatX H_x = fj.denseHx();
      H = MatX::Zero(H_x.rows(), cols);
      for (std::size_t k = 0; k < track.clone_times.size(); ++k) {
        H.middleCols(column_of[track.clone_times[k]], 6) = H_x.middleCols(6 * static_cast<long>(k), 6);
      }
      if (offset && fj.hasGroundRow()) H(H.rows() - 1, cols - 1) = fj.ground_H_offset;
      MatX H_f = fj.H_f;
      r_o = fj.r;
      nullspaceProjectInPlace(H_f, H, r_o);
      if (!gate) return true;
      const MatX S = state.projectCovariance(H, blocks) + sigma * sigma * MatX::Identity(H.rows(), H.rows());
      const double d2 = r_o.dot(S.ldlt().solve(r_o));
      return d2 <= options.chi2_multiplier * chiSquareQuantile(static_cast<int>(H.rows()), 0.95);
    };
    MatX H;
    VecX r_o;
    bool passed = project(H, r_o);
    if (!passed && fj.hasGroundRow()) {
      removeGroundRow(&fj);
      passed = project(H, r_o);
    }
    if (!passed) {
      ++*gated;
      continue;
    }
    if (fj.hasGroundRow() && ground_rows != nullptr) ++*ground_rows;
    rows += static_cast<int>(H.rows());
    H_rows.push_back(H);
    r_rows.push_back(r_o);
  }
  MatX H(rows, cols);
  VecX r(rows);
  int row = 0;
  for (std::size_t i = 0; i < H_rows.size(); ++i) {
    H.middleRows(row, H_rows[i].rows()) = H_rows[i];
    r.segment(row, r_rows[i].size()) = r_rows[i];
    row += static_cast<int>(H_rows[i].rows());
  }
  REQUIRE(state.update(H, blocks, r, MatX::Identity(rows, rows) * sigma * sigma).ok());
  return static_cast<int>(H_rows.size());
}

double maxAbs(const MatX& A) { return A.cwiseAbs().maxCoeff(); }

// The updater with `options` and T_I_O on a copy of the scene's state,
// checked against referenceUpdate (FEJ, gated, with the ground rows): the
// same tracks used, the same ground rows, the same state and covariance.
// Returns the updater's state; its stats go to *stats.
State updateMatchingReference(const Scene& scene, const MsckfOptions& options, const Pose& T_I_O,
                              MsckfStats* stats) {
  State fast = *scene.state;
  *stats = MsckfUpdater(options, scene.T_I_C, kFocalPx, T_I_O).update(fast, scene.tracks);
  REQUIRE(stats->update_ok);
  State reference = *scene.state;
  int gated = 0, ground_rows = 0;
  const int used = referenceUpdate(reference, scene.tracks, scene.T_I_C, T_I_O, options, true, true, &gated,
                                   &ground_rows);
  CHECK(stats->used == used);
  CHECK(stats->ground_rows == ground_rows);
  CHECK(boxminus(fast, reference).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(maxAbs(fast.covariance() - reference.covariance()) < 1e-9 * maxAbs(scene.state->covariance()));
  return fast;
}

}  // namespace

TEST_CASE("MSCKF update in either form equals the uncompressed update", "[msckf]") {
  // The rows stacked up to 0 (normal equations throughout), 0.5 (stacked, then
  // turned into normal equations) and 10 times the 66 clone columns (stacked throughout).
  const double stacked_rows_fraction = GENERATE(0.0, 0.5, 10.0);
  for (const std::uint32_t seed : {61u, 62u, 63u}) {
    std::mt19937 rng(seed);
    const Scene scene = makeScene(rng, 11, 30, 0.0);
    MsckfOptions options;
    options.stacked_rows_fraction = stacked_rows_fraction;
    options.max_features = 40;
    options.chi2_multiplier = 100.0;  // keep every track: the reference has no gate
    const MsckfUpdater updater(options, scene.T_I_C, kFocalPx, scene.T_I_O);
    State fast = *scene.state;
    const MsckfStats stats = updater.update(fast, scene.tracks);
    REQUIRE(stats.update_ok);
    REQUIRE(stats.gated_out == 0);
    REQUIRE(stats.rows > 66);  // more rows than columns: the compression of either form ran
    State reference = *scene.state;
    REQUIRE(referenceUpdate(reference, scene.tracks, scene.T_I_C, scene.T_I_O, options, true) == stats.used);
    REQUIRE(stats.used >= 25);

    const VecX moved = boxminus(reference, *scene.state);
    REQUIRE(moved.norm() > 1e-6);  // the update did something
    CHECK(boxminus(fast, reference).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(maxAbs(fast.covariance() - reference.covariance()) < 1e-9 * maxAbs(scene.state->covariance()));
    // The update must have reduced the clones' uncertainty by much more than the tolerance.
    CHECK(maxAbs(scene.state->covariance() - reference.covariance()) > 1e-3 * maxAbs(scene.state->covariance()));
  }
}

TEST_CASE("MSCKF update honours use_fej: Jacobians at the first or at the current estimates", "[msckf]") {
  std::mt19937 rng(64);
  // First estimates 2 cm / 0.02 rad off the current clone poses.
  const Scene scene = makeScene(rng, 8, 15, 0.02);
  for (const bool use_fej : {true, false}) {
    MsckfOptions options;
    options.use_fej = use_fej;
    options.fej_reset_correction_m = -1.0;  // plain FEJ: the first estimates as they are
    options.chi2_multiplier = 100.0;  // keep every track: the reference has no gate
    const MsckfUpdater updater(options, scene.T_I_C, kFocalPx, scene.T_I_O);
    State fast = *scene.state;
    const MsckfStats stats = updater.update(fast, scene.tracks);
    REQUIRE(stats.update_ok);
    REQUIRE(stats.gated_out == 0);
    REQUIRE(stats.used >= 12);
    State same = *scene.state;
    REQUIRE(referenceUpdate(same, scene.tracks, scene.T_I_C, scene.T_I_O, options, use_fej) == stats.used);
    State other = *scene.state;
    referenceUpdate(other, scene.tracks, scene.T_I_C, scene.T_I_O, options, !use_fej);
    const double scale = maxAbs(scene.state->covariance());
    CHECK(boxminus(fast, same).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(maxAbs(fast.covariance() - same.covariance()) < 1e-9 * scale);
    // Linearizing at the other poses gives a clearly different update.
    CHECK(maxAbs(fast.covariance() - other.covariance()) > 1e-6 * scale);
    // First estimates are never changed by the update.
    for (const auto& [t, c] : fast.clones()) {
      CHECK(boxminus(c.T_G_I_fej, scene.state->clone(t).T_G_I_fej).norm() == 0.0);
    }
  }
}

TEST_CASE("MSCKF update gates the same tracks as the dense projected gate", "[msckf]") {
  std::mt19937 rng(65);
  Scene scene = makeScene(rng, 11, 30, 0.0);
  // Every third track gets one observation 2-6 px off: small enough to pass the
  // coarse triangulation check (8 px), large enough for the gate to notice some.
  std::uniform_real_distribution<double> px(2.0, 6.0);
  for (std::size_t i = 0; i < scene.tracks.size(); i += 3) {
    FeatureTrack& track = scene.tracks[i];
    track.xy[track.xy.size() / 2] += Vec2(px(rng), -px(rng)) / kFocalPx;
  }
  MsckfOptions options;
  options.max_features = 40;
  const MsckfUpdater updater(options, scene.T_I_C, kFocalPx, scene.T_I_O);
  State fast = *scene.state;
  const MsckfStats stats = updater.update(fast, scene.tracks);
  REQUIRE(stats.update_ok);
  State reference = *scene.state;
  int gated = 0;
  const int used = referenceUpdate(reference, scene.tracks, scene.T_I_C, scene.T_I_O, options, true, true, &gated);
  CHECK(stats.gated_out == gated);
  CHECK(stats.used == used);
  CHECK(gated >= 3);  // the gate had something to do
  CHECK(used >= 15);
  CHECK(boxminus(fast, reference).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(maxAbs(fast.covariance() - reference.covariance()) < 1e-9 * maxAbs(scene.state->covariance()));
}

TEST_CASE("MSCKF update with ground rows equals the dense update with them", "[msckf][ground]") {
  std::mt19937 rng(66);
  const Scene scene = makeScene(rng, 11, 10, 0.0, 20);
  MsckfOptions options;
  options.max_features = 40;
  REQUIRE(options.ground.enabled);
  MsckfStats stats;
  const State fast = updateMatchingReference(scene, options, scene.T_I_O, &stats);
  CHECK(stats.ground_rows >= 15);
  CHECK(stats.ground_rejected == 0);
  // The rows add information: without them the update differs.
  MsckfOptions plain_options = options;
  plain_options.ground.enabled = false;
  State plain = *scene.state;
  MsckfUpdater(plain_options, scene.T_I_C, kFocalPx, scene.T_I_O).update(plain, scene.tracks);
  CHECK(maxAbs(fast.covariance() - plain.covariance()) > 1e-6 * maxAbs(scene.state->covariance()));
}

TEST_CASE("MSCKF update with ground rows and the ground offset equals the dense update", "[msckf][ground]") {
  std::mt19937 rng(68);
  // The ground 2 cm under O's plane, the offset estimated from 0 with a 3 cm prior.
  const Scene scene = makeScene(rng, 11, 10, 0.0, 20, 0.0, 0.03);
  REQUIRE(scene.state->hasGroundOffset());
  MsckfOptions options;
  options.max_features = 40;
  for (const bool stacked : {true, false}) {
    options.stacked_rows_fraction = stacked ? 50.0 : 0.0;
    INFO((stacked ? "Kalman form" : "information form"));
    const Pose T_I_O_high = Pose(scene.T_I_O.R, scene.T_I_O.p + Vec3(0.0, 0.0, 0.02));
    MsckfStats stats;
    const State fast = updateMatchingReference(scene, options, T_I_O_high, &stats);
    CHECK(stats.ground_rows >= 15);
    // The rows see the ground 2 cm under the plane: the offset moves there and its sigma shrinks.
    const int o = fast.groundOffsetBlock().offset;
    CHECK(fast.groundOffset() == Approx(-0.02).margin(0.006));
    CHECK(std::sqrt(fast.covariance()(o, o)) < 0.01);
  }
}

TEST_CASE("a ground row the gate refuses leaves the feature its bearings", "[msckf][ground]") {
  std::mt19937 rng(67);
  // Every second ground point 0.3 m up: taken for ground (max_height_m 0.5
  // here), but far off a ground 5 mm rough.
  const Scene scene = makeScene(rng, 11, 0, 0.0, 20, 0.3);
  MsckfOptions options;
  options.max_features = 40;
  options.ground.max_height_m = 0.5;
  options.ground.sigma_m = 0.005;
  options.ground.sigma_slope = 0.0;
  options.ground.sigma_curvature = 0.0;
  const MsckfUpdater updater(options, scene.T_I_C, kFocalPx, scene.T_I_O);
  State fast = *scene.state;
  const MsckfStats stats = updater.update(fast, scene.tracks);
  REQUIRE(stats.update_ok);
  CHECK(stats.ground_rejected >= 5);
  CHECK(stats.ground_rows >= 5);
  CHECK(stats.used >= 18);  // the refused ones are used without their row
  State reference = *scene.state;
  int gated = 0, ground_rows = 0;
  CHECK(referenceUpdate(reference, scene.tracks, scene.T_I_C, scene.T_I_O, options, true, true, &gated,
                        &ground_rows) == stats.used);
  CHECK(ground_rows == stats.ground_rows);
  CHECK(boxminus(fast, reference).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("MSCKF update falls back to current-estimate Jacobians where the first estimates no longer fit", "[msckf][fej]") {
  std::mt19937 rng(64);
  // First estimates 2 cm / 0.02 rad off the current poses: tens of pixels in every track.
  const Scene scene = makeScene(rng, 8, 15, 0.02);
  MsckfOptions options;
  options.chi2_multiplier = 100.0;  // keep every track: the reference has no gate
  options.fej_max_discrepancy_sigma = 1.0;
  options.fej_reset_correction_m = -1.0;  // the check only matters for stale first estimates
  REQUIRE(options.use_fej);
  const MsckfUpdater updater(options, scene.T_I_C, kFocalPx, scene.T_I_O);
  State fast = *scene.state;
  const MsckfStats stats = updater.update(fast, scene.tracks);
  REQUIRE(stats.used >= 12);
  State current = *scene.state;
  REQUIRE(referenceUpdate(current, scene.tracks, scene.T_I_C, scene.T_I_O, options, false) == stats.used);
  State first = *scene.state;
  referenceUpdate(first, scene.tracks, scene.T_I_C, scene.T_I_O, options, true);
  const double scale = maxAbs(scene.state->covariance());
  CHECK(maxAbs(fast.covariance() - current.covariance()) < 1e-9 * scale);
  CHECK(boxminus(fast, current).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(maxAbs(fast.covariance() - first.covariance()) > 1e-6 * scale);
}

namespace {

// The information an update of the clones added: P_cc^-1(after) - P_cc^-1(before)
// for the clones' marginal covariance P_cc (= H^T R^-1 H for a measurement of the
// clones only; the whole P is singular here: the newest clone is the IMU pose).
MatX cloneInformationGain(const State& before, const State& after) {
  const int o = before.clones().begin()->second.offset;
  const int n = static_cast<int>(before.clones().size()) * 6;
  const MatX P0 = before.covariance().block(o, o, n, n);
  const MatX P1 = after.covariance().block(o, o, n, n);
  return MatX(P1.inverse()) - MatX(P0.inverse());
}

// The global yaw (about z) and the three translations as clone-error
// directions, at each clone's first estimate (the filter's linearization point).
MatX cloneNullspaceAtFirstEstimates(const State& state) {
  MatX N = MatX::Zero(static_cast<int>(state.clones().size()) * 6, 4);
  int row = 0;
  for (const auto& [t, c] : state.clones()) {
    (void)t;
    const Vec3 g(0.0, 0.0, 1.0);
    N.block<3, 1>(row, 0) = c.T_G_I_fej.R.transpose() * g;
    N.block<3, 1>(row + 3, 0) = -skew(c.T_G_I_fej.p) * g;
    N.block<3, 3>(row + 3, 1) = Mat3::Identity();
    row += 6;
  }
  return N;
}

// |gain N| relative to |gain| |N|: 0 when the update adds no information along N.
double relativeGainAlong(const MatX& gain, const MatX& N) {
  return (gain * N).norm() / (gain.norm() * N.norm());
}

}  // namespace

TEST_CASE("MSCKF update re-linearizes the clones first when asked: equals resetting them, then FEJ", "[msckf][fej]") {
  std::mt19937 rng(66);
  // First estimates 2 cm / 0.02 rad off the current poses.
  const Scene scene = makeScene(rng, 8, 15, 0.02);
  MsckfOptions options;
  options.chi2_multiplier = 100.0;  // keep every track: the reference has no gate
  REQUIRE(options.use_fej);
  const double scale = maxAbs(scene.state->covariance());
  SECTION("every clone (threshold 0)") {
    options.fej_reset_correction_m = 0.0;
    State fast = *scene.state;
    const MsckfStats stats = MsckfUpdater(options, scene.T_I_C, kFocalPx, scene.T_I_O).update(fast, scene.tracks);
    REQUIRE(stats.update_ok);
    CHECK(stats.fej_resets == 8);
    State reference = *scene.state;
    for (const auto& [t, c] : scene.state->clones()) {
      reference.resetCloneFirstEstimate(t, cloneRelinearizationJacobian(c.T_G_I_fej, c.T_G_I));
    }
    REQUIRE(referenceUpdate(reference, scene.tracks, scene.T_I_C, scene.T_I_O, options, true) == stats.used);
    REQUIRE(stats.used >= 12);
    CHECK(boxminus(fast, reference).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(maxAbs(fast.covariance() - reference.covariance()) < 1e-9 * scale);
    for (const auto& [t, c] : fast.clones()) {
      CHECK(boxminus(c.T_G_I_fej, scene.state->clone(t).T_G_I).norm() == 0.0);  // the pre-update estimate
    }
  }
  SECTION("only clones corrected by more than the threshold") {
    double largest = 0.0;
    for (const auto& [t, c] : scene.state->clones()) {
      (void)t;
      largest = std::max(largest, cloneCorrectionSize(c.T_G_I_fej, c.T_G_I));
    }
    options.fej_reset_correction_m = 1.01 * largest;
    State none = *scene.state;
    CHECK(MsckfUpdater(options, scene.T_I_C, kFocalPx, scene.T_I_O).update(none, scene.tracks).fej_resets == 0);
    State plain = *scene.state;
    referenceUpdate(plain, scene.tracks, scene.T_I_C, scene.T_I_O, options, true);
    CHECK(maxAbs(none.covariance() - plain.covariance()) < 1e-9 * scale);
    options.fej_reset_correction_m = 0.99 * largest;
    State one = *scene.state;
    CHECK(MsckfUpdater(options, scene.T_I_C, kFocalPx, scene.T_I_O).update(one, scene.tracks).fej_resets == 1);
  }
}

TEST_CASE("Re-linearized clones gain no information along global yaw and translation, mixed points do", "[msckf][fej]") {
  std::mt19937 rng(67);
  const Scene scene = makeScene(rng, 8, 15, 0.02);
  MsckfOptions options;
  options.chi2_multiplier = 100.0;
  options.fej_reset_correction_m = -1.0;
  // FEJ: the Jacobians' nullspace is the state's (at the first estimates).
  State fej = *scene.state;
  REQUIRE(MsckfUpdater(options, scene.T_I_C, kFocalPx, scene.T_I_O).update(fej, scene.tracks).used >= 12);
  const MatX N_fej = cloneNullspaceAtFirstEstimates(*scene.state);
  CHECK(relativeGainAlong(cloneInformationGain(*scene.state, fej), N_fej) < 1e-7);
  // Current-estimate Jacobians against a state linearized at the first estimates: spurious information.
  options.use_fej = false;
  State current = *scene.state;
  REQUIRE(MsckfUpdater(options, scene.T_I_C, kFocalPx, scene.T_I_O).update(current, scene.tracks).used >= 12);
  CHECK(relativeGainAlong(cloneInformationGain(*scene.state, current), N_fej) > 1e-4);
  // Re-linearized: current-estimate Jacobians, and the nullspace moved with them.
  options.use_fej = true;
  options.fej_reset_correction_m = 0.0;
  State reset = *scene.state;
  REQUIRE(MsckfUpdater(options, scene.T_I_C, kFocalPx, scene.T_I_O).update(reset, scene.tracks).used >= 12);
  State prior = *scene.state;
  for (const auto& [t, c] : scene.state->clones()) {
    prior.resetCloneFirstEstimate(t, cloneRelinearizationJacobian(c.T_G_I_fej, c.T_G_I));
  }
  CHECK(relativeGainAlong(cloneInformationGain(prior, reset), cloneNullspaceAtFirstEstimates(prior)) < 1e-7);
}

TEST_CASE("low-parallax tracks of a turn in place correct the clones' rotations", "[msckf][low_parallax]") {
  // Eight clones turning in place, 6 deg apart, the camera 0.12 m ahead of
  // the IMU: 5-15 m away the baseline is far too short to triangulate. The
  // filter's clones drift in rotation by 2 mrad per clone (a random walk, as
  // the state's propagation noise between clones allows: 1 mrad); the
  // observations are exact.
  std::mt19937 rng(68);
  std::normal_distribution<double> n(0.0, 1.0);
  const Pose T_I_C = test::forwardCameraExtrinsics();
  std::vector<Pose> truth, estimate;
  Vec3 drift = Vec3::Zero();
  for (int k = 0; k < 8; ++k) {
    truth.emplace_back(Exp(Vec3(0.0, 0.0, 0.1 * k)), Vec3(1.0, 2.0, 0.3));
    estimate.emplace_back(truth.back().R * Exp(drift), truth.back().p);
    drift += 0.001 * Vec3(n(rng), n(rng), n(rng));
  }
  std::vector<TimeNs> times;
  const State state = test::stateWithClones(estimate, &times);
  std::vector<FeatureTrack> tracks;
  std::uniform_real_distribution<double> u(-1.0, 1.0), depth(5.0, 15.0);
  for (int i = 0; i < 30; ++i) {
    // Seen by 4 consecutive clones, inside their field of view.
    const int k0 = i % 5;
    const std::vector<Pose> seen(truth.begin() + k0, truth.begin() + k0 + 4);
    Vec3 p_G_f;
    do {
      const double z = depth(rng);
      p_G_f = (seen[2] * T_I_C) * Vec3(0.3 * z * u(rng), 0.3 * z * u(rng), z);
    } while (!test::visibleInAll(seen, T_I_C, p_G_f));
    FeatureTrack track;
    track.id = i;
    for (const CloneObservation& o : test::observe(seen, T_I_C, p_G_f)) track.xy.push_back(o.xy);
    track.clone_times.assign(times.begin() + k0, times.begin() + k0 + 4);
    tracks.push_back(track);
  }
  // The relative rotation error of each clone against the first (global yaw is unobservable).
  const auto relative_error = [&](const State& s) {
    double worst = 0.0;
    const Mat3 R0 = s.clone(times.front()).T_G_I.R;
    for (std::size_t k = 1; k < times.size(); ++k) {
      const Mat3 R_est = R0.transpose() * s.clone(times[k]).T_G_I.R;
      const Mat3 R_true = truth.front().R.transpose() * truth[k].R;
      worst = std::max(worst, Log(R_true.transpose() * R_est).norm());
    }
    return worst;
  };
  MsckfOptions options;
  options.ground.enabled = false;
  options.chi2_multiplier = 100.0;  // the clones start far off: keep every track
  State dropped = state;
  const MsckfStats none = MsckfUpdater(options, T_I_C, kFocalPx).update(dropped, tracks);
  CHECK(none.used == 0);
  CHECK(none.triangulation_failed == 30);

  options.low_parallax_depth_m = 20.0;
  State used = state;
  const MsckfStats stats = MsckfUpdater(options, T_I_C, kFocalPx).update(used, tracks);
  REQUIRE(stats.update_ok);
  CHECK(stats.used == 30);
  CHECK(stats.low_parallax == 30);
  const double before = relative_error(state), after = relative_error(used);
  WARN("relative rotation error " << before << " -> " << after << " rad");
  CHECK(before > 0.003);
  // One update halves it (1 px bearings against a 1 mrad-per-clone prior:
  // measured 0.0036 -> 0.0018 rad).
  CHECK(after < 0.6 * before);
  // Only for clones that hardly move: the same tracks in a window whose
  // clones are 5 cm apart (15 cm over a track, above low_parallax_max_travel_m)
  // are dropped.
  std::vector<Pose> moving = estimate;
  for (std::size_t k = 0; k < moving.size(); ++k) moving[k].p += Vec3(0.05 * static_cast<double>(k), 0.0, 0.0);
  std::vector<TimeNs> moving_times;
  State moving_state = test::stateWithClones(moving, &moving_times);
  REQUIRE(moving_times == times);
  CHECK(MsckfUpdater(options, T_I_C, kFocalPx).update(moving_state, tracks).used == 0);
  // The depth the tracks are placed at does not matter: it is eliminated.
  for (const double depth_m : {8.0, 1000.0}) {
    options.low_parallax_depth_m = depth_m;
    State other = state;
    REQUIRE(MsckfUpdater(options, T_I_C, kFocalPx).update(other, tracks).used == 30);
    CHECK(boxminus(other, used).cwiseAbs().maxCoeff() < 0.02 * (after + before));
  }
}
