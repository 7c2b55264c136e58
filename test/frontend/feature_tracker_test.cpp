#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <vector>

#include "core/so3.h"
#include "frontend/feature_tracker.h"
#include "support/frontend_config.h"
#include "support/synthetic_image.h"

using namespace skidvio;
using namespace skidvio::test;

namespace {

constexpr double kDeg = M_PI / 180.0;

/// Texture large enough for views shifted by tens of px and rotated a few deg.
const AnalyticTexture& texture() {
  static const AnalyticTexture t(1000.0, 800.0, 7u, 900);
  return t;
}

/// The view offset that centres a 640x400 frame on the texture.
const cv::Point2d kOffset(180.0, 200.0);

cv::Mat view(double angle_rad, const cv::Point2d& shift) {
  return texture().render(viewMap(angle_rad, kOffset + shift, syntheticPrincipalPoint()), syntheticViewSize());
}

cv::Matx23d mapOf(double angle_rad, const cv::Point2d& shift) {
  return viewMap(angle_rad, kOffset + shift, syntheticPrincipalPoint());
}

std::map<std::int64_t, Vec2> byId(const FeatureFrame& frame) {
  std::map<std::int64_t, Vec2> out;
  for (const FeatureObservation& f : frame.features) out[f.feature_id] = f.uv;
  return out;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

/// Tracking errors (px) of the features of `first` found again in `second`,
/// against the true map between the views.
std::vector<double> trackErrors(const FeatureFrame& first, const FeatureFrame& second, const cv::Matx23d& M1,
                                const cv::Matx23d& M2) {
  const std::map<std::int64_t, Vec2> before = byId(first);
  std::vector<double> errors;
  for (const FeatureObservation& f : second.features) {
    const auto it = before.find(f.feature_id);
    if (it == before.end()) continue;
    const cv::Point2d expected = mapBetweenViews(M1, M2, cv::Point2d(it->second.x(), it->second.y()));
    errors.push_back(std::hypot(f.uv.x() - expected.x, f.uv.y() - expected.y));
  }
  return errors;
}

// One frame, then the same view shifted by `shift`: the second frame's
// statistics and the median tracking error (px).
struct ShiftTracked {
  TrackingStats stats;
  double median_error_px = 0.0;
};

ShiftTracked trackShift(const FrontendOptions& options, const cv::Point2d& shift) {
  FeatureTracker tracker(options, syntheticCamera());
  ShiftTracked out;
  const FeatureFrame f1 = tracker.track(0, view(0.0, {0.0, 0.0}));
  const FeatureFrame f2 = tracker.track(100, view(0.0, shift), &out.stats);
  const std::vector<double> errors = trackErrors(f1, f2, mapOf(0.0, {0.0, 0.0}), mapOf(0.0, shift));
  if (!errors.empty()) out.median_error_px = percentile(errors, 0.5);
  return out;
}

int countPrevious(const TrackingStats& s) {
  return s.tracked + s.lost_flow + s.lost_border + s.lost_fb + s.lost_undistort + s.lost_ransac;
}

}  // namespace

TEST_CASE("FeatureTracker: tracks follow a known subpixel shift and rotation", "[frontend]") {
  struct Motion {
    double angle_rad;
    cv::Point2d shift;
    double median_px, p95_px;  // error bounds
  };
  // Translational KLT is biased under in-plane rotation (the window rotates
  // about the corner): about 0.1 px per degree, see docs/frontend.md.
  const Motion motions[] = {
      {0.0, {0.37, -0.21}, 0.03, 0.05},           // subpixel shift
      {0.0, {3.37, -2.61}, 0.03, 0.05},           // a few pixels
      {0.5 * kDeg, {1.23, 0.77}, 0.1, 0.1},       // rotation about the principal point plus a shift
      {-3.0 * kDeg, {-22.6, 14.3}, 0.4, 0.6},     // keyframe-sized motion, needs the pyramid
  };
  for (const Motion& m : motions) {
    INFO("angle " << m.angle_rad / kDeg << " deg, shift " << m.shift);
    FeatureTracker tracker(FrontendOptions{}, syntheticCamera());
    TrackingStats s1, s2;
    const FeatureFrame f1 = tracker.track(0, view(0.0, {0.0, 0.0}), &s1);
    const FeatureFrame f2 = tracker.track(100, view(m.angle_rad, m.shift), &s2);
    REQUIRE(s1.total == 150);
    const std::vector<double> errors = trackErrors(f1, f2, mapOf(0.0, {0.0, 0.0}), mapOf(m.angle_rad, m.shift));
    REQUIRE(static_cast<int>(errors.size()) == s2.tracked);
    // Nearly all features stay in view and are kept (the largest motion moves ~25 px out of view).
    CHECK(s2.tracked >= 125);
    CHECK(s2.lost_ransac <= 2);
    CHECK(percentile(errors, 0.5) < m.median_px);
    CHECK(percentile(errors, 0.95) < m.p95_px);
    CHECK(percentile(errors, 1.0) < 2.0 * m.p95_px);
  }
}

TEST_CASE("FeatureTracker: a patch moving against the scene is removed by RANSAC", "[frontend]") {
  // A scene of two planes, so that its essential matrix is unique (a single
  // plane has two, and a patch may fit the second): the texture, and sparse
  // shapes at half its depth in front of it. The camera rolls 1 deg and
  // translates parallel to the planes: the image shifts by `shift` for the
  // far plane and by twice that for the near one, and every epipolar line is
  // parallel to `shift`. A patch of the image moves 7 px more,
  // perpendicular to it: off every epipolar line.
  static const AnalyticTexture near_layer(1000.0, 800.0, 11u, 150);
  const double angle = 1.0 * kDeg;
  const cv::Point2d shift(12.0, -7.0);
  const cv::Point2d across = cv::Point2d(7.0, 12.0) * (1.0 / std::hypot(7.0, 12.0));
  const auto scene = [&](double a, const cv::Point2d& s) {
    cv::Mat_<float> image(syntheticViewSize(), 128.0f);
    texture().paint(image, mapOf(a, s));
    near_layer.paint(image, mapOf(a, 2.0 * s));
    cv::Mat grey;
    image.convertTo(grey, CV_8U);
    return grey;
  };
  const cv::Rect patch(380, 180, 200, 150);
  const cv::Mat first = scene(0.0, {0.0, 0.0});
  cv::Mat second = scene(angle, shift);
  scene(angle, shift + 7.0 * across)(patch).copyTo(second(patch));

  FeatureTracker tracker(FrontendOptions{}, syntheticCamera());
  TrackingStats s2;
  const FeatureFrame f1 = tracker.track(0, first);
  const FeatureFrame f2 = tracker.track(1, second, &s2);

  // Features well inside the patch (not on its edge, where KLT sees both motions).
  const cv::Rect inner(patch.x + 15, patch.y + 15, patch.width - 30, patch.height - 30);
  std::set<std::int64_t> in_patch;
  for (const FeatureObservation& f : f1.features)
    if (inner.contains(cv::Point2d(f.uv.x(), f.uv.y()))) in_patch.insert(f.feature_id);
  REQUIRE(in_patch.size() >= 10);

  int survivors_in_patch = 0;
  for (const FeatureObservation& f : f2.features)
    if (in_patch.count(f.feature_id)) ++survivors_in_patch;
  CHECK(survivors_in_patch == 0);
  CHECK(s2.ransac_fitted);
  CHECK(s2.lost_ransac >= static_cast<int>(in_patch.size()) - 3);  // a few may fail the FB check instead
  INFO("tracked " << s2.tracked << ", lost: flow " << s2.lost_flow << ", border " << s2.lost_border << ", fb "
                   << s2.lost_fb << ", ransac " << s2.lost_ransac);
  // Corners of near shapes over the far plane are occlusion boundaries, not
  // rigid patches: many of those fail the forward-backward check.
  CHECK(s2.tracked >= 60);

  // Every surviving track lies on its epipolar line: undoing the roll leaves
  // a motion parallel to `shift`. The RANSAC threshold (1 px) bounds the
  // Sampson distance, which shares the residual between the two images: a
  // pair is kept up to sqrt(2) px of motion across its line.
  const std::map<std::int64_t, Vec2> before = byId(f1);
  const cv::Point2d c = syntheticPrincipalPoint();
  const double ca = std::cos(angle), sa = std::sin(angle);
  double worst_px = 0.0;
  for (const FeatureObservation& f : f2.features) {
    const auto it = before.find(f.feature_id);
    if (it == before.end()) continue;
    const cv::Point2d d2(f.uv.x() - c.x, f.uv.y() - c.y), d1(it->second.x() - c.x, it->second.y() - c.y);
    const cv::Point2d motion(ca * d2.x - sa * d2.y - d1.x, sa * d2.x + ca * d2.y - d1.y);
    worst_px = std::max(worst_px, std::abs(motion.dot(across)));
  }
  CHECK(worst_px < std::sqrt(2.0) * FrontendOptions{}.ransac_threshold_px);

  // Without RANSAC the patch's tracks survive: the check above is RANSAC's doing.
  FrontendOptions no_ransac;
  no_ransac.ransac_model = OutlierRejectionModel::kNone;
  FeatureTracker plain(no_ransac, syntheticCamera());
  plain.track(0, first);
  TrackingStats s_plain;
  const FeatureFrame g2 = plain.track(1, second, &s_plain);
  CHECK(s_plain.lost_ransac == 0);
  int plain_survivors = 0;
  for (const FeatureObservation& f : g2.features)
    if (in_patch.count(f.feature_id)) ++plain_survivors;  // same detector on the same image: same ids
  CHECK(plain_survivors >= static_cast<int>(in_patch.size()) - 3);
}

TEST_CASE("FeatureTracker: ids persist while tracked, new ids are fresh", "[frontend]") {
  FeatureTracker tracker(FrontendOptions{}, syntheticCamera());
  const cv::Point2d shifts[] = {{0.0, 0.0}, {-9.5, 4.2}, {-19.0, 8.4}, {-28.5, 12.6}};
  std::map<std::int64_t, Vec2> previous;
  std::int64_t max_id_so_far = -1;
  TimeNs t = 1000;
  for (int k = 0; k < 4; ++k) {
    INFO("frame " << k);
    TrackingStats s;
    const FeatureFrame f = tracker.track(t, view(0.5 * kDeg * k, shifts[k]), &s);
    CHECK(f.t_ns == t);
    t += 100'000'000;
    std::set<std::int64_t> ids;
    int continued = 0, fresh = 0;
    for (const FeatureObservation& o : f.features) {
      CHECK(ids.insert(o.feature_id).second);  // unique within the frame
      if (previous.count(o.feature_id)) {
        ++continued;
      } else {
        CHECK(o.feature_id > max_id_so_far);  // never a reused or old id
        ++fresh;
      }
    }
    CHECK(continued == s.tracked);
    CHECK(fresh == s.new_features);
    // Tracked features come first, in the previous frame's order.
    for (int i = 0; i < s.tracked; ++i) CHECK(previous.count(f.features[static_cast<std::size_t>(i)].feature_id));
    if (k > 0) CHECK(s.tracked >= 120);
    if (k == 0) CHECK(f.features.front().feature_id == 0);
    for (std::int64_t id : ids) max_id_so_far = std::max(max_id_so_far, id);
    previous = byId(f);
  }

  // After a reset nothing is tracked, and ids still only grow.
  tracker.reset();
  TrackingStats s;
  const FeatureFrame f = tracker.track(t, view(0.0, {0.0, 0.0}), &s);
  CHECK(s.tracked == 0);
  CHECK(s.new_features == 150);
  for (const FeatureObservation& o : f.features) CHECK(o.feature_id > max_id_so_far);
}

TEST_CASE("FeatureTracker: statistics account for every feature", "[frontend]") {
  FeatureTracker tracker(FrontendOptions{}, syntheticCamera());
  TrackingStats s1, s2;
  tracker.track(0, view(0.0, {0.0, 0.0}), &s1);
  CHECK(s1.tracked == 0);
  CHECK(s1.new_features == 150);
  CHECK(s1.total == 150);
  // A large shift pushes a band of features out of view: border losses.
  tracker.track(1, view(0.0, {40.0, 0.0}), &s2);
  CHECK(countPrevious(s2) == s1.total);
  CHECK(s2.total == s2.tracked + s2.new_features);
  CHECK(s2.lost_border > 0);
  CHECK(s2.total == 150);
}

TEST_CASE("FeatureTracker: a stationary camera keeps every track in place", "[frontend]") {
  FeatureTracker tracker(FrontendOptions{}, syntheticCamera());
  const cv::Mat image = view(0.0, {0.0, 0.0});
  TrackingStats s;
  const FeatureFrame f1 = tracker.track(0, image);
  const FeatureFrame f2 = tracker.track(1, image, &s);
  CHECK(s.tracked == static_cast<int>(f1.features.size()));
  CHECK(s.lost_ransac == 0);
  CHECK(s.new_features == 0);
  const std::map<std::int64_t, Vec2> before = byId(f1);
  for (const FeatureObservation& o : f2.features) CHECK((o.uv - before.at(o.feature_id)).norm() < 0.01);
}

TEST_CASE("FeatureTracker: no feature lies in or next to the mask", "[frontend]") {
  // Zero mask on the left quarter of the image (the robot's body).
  cv::Mat mask(syntheticViewSize(), CV_8UC1, cv::Scalar(255));
  mask(cv::Rect(0, 0, 160, 400)).setTo(0);
  FrontendOptions options;
  FeatureTracker tracker(options, syntheticCamera(), mask);
  // Moving right to left: features drift into the masked region.
  TrackingStats s;
  std::vector<FeatureFrame> frames;
  for (int k = 0; k < 3; ++k) frames.push_back(tracker.track(k, view(0.0, {12.0 * k, 0.0}), &s));
  for (const FeatureFrame& f : frames)
    for (const FeatureObservation& o : f.features) CHECK(o.uv.x() >= 160.0 + options.border_px - 1.0);
  CHECK(s.lost_border > 0);
  CHECK(tracker.usableRegion().at<unsigned char>(200, 165) == 0);  // grown by border_px
  CHECK(tracker.usableRegion().at<unsigned char>(200, 175) != 0);
}

TEST_CASE("FeatureTracker: bad images and timestamps are rejected", "[frontend]") {
  FeatureTracker tracker(FrontendOptions{}, syntheticCamera());
  CHECK_THROWS_AS(tracker.track(0, cv::Mat(300, 640, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
  CHECK_THROWS_AS(tracker.track(0, cv::Mat(400, 640, CV_8UC3, cv::Scalar(0))), std::invalid_argument);
  tracker.track(5, view(0.0, {0.0, 0.0}));
  CHECK_THROWS_AS(tracker.track(5, view(0.0, {1.0, 0.0})), std::invalid_argument);
  FrontendOptions bad;
  bad.klt_window_px = 20;
  CHECK_THROWS_AS(FeatureTracker(bad, syntheticCamera()), std::invalid_argument);
  CHECK_THROWS_AS(FeatureTracker(FrontendOptions{}, nullptr), std::invalid_argument);
  CHECK_THROWS_AS(FeatureTracker(FrontendOptions{}, syntheticCamera(), cv::Mat(10, 10, CV_8UC1)),
                  std::invalid_argument);
}

TEST_CASE("FeatureTracker: the gyro-predicted rotation keeps tracks the plain KLT loses", "[frontend][rotation]") {
  // A roll about the optical axis (the camera frame turns by -a about z, see
  // rotation_prediction_test.cpp) with a small shift the rotation does not
  // explain. Two pyramid levels cannot bridge the ~30-80 px the outer
  // features move; the predicted start leaves only the shift to find.
  const double a = 10.0 * kDeg;
  const cv::Point2d shift(2.5, -1.5);
  FrontendOptions options;
  options.klt_pyramid_levels = 1;
  const Mat3 R_C1_C0 = Exp(Vec3(0.0, 0.0, -a));
  const cv::Mat image0 = view(0.0, {0.0, 0.0}), image1 = view(a, shift);

  FeatureTracker plain(options, syntheticCamera());
  TrackingStats plain_stats;
  plain.track(0, image0);
  plain.track(100, image1, &plain_stats);

  FeatureTracker aided(options, syntheticCamera());
  TrackingStats aided_stats;
  const FeatureFrame a0 = aided.track(0, image0);
  const FeatureFrame a1 = aided.track(100, image1, &aided_stats, R_C1_C0);

  // The option turns the prediction off.
  FrontendOptions off = options;
  off.klt_predict_rotation = false;
  FeatureTracker ignored(off, syntheticCamera());
  TrackingStats ignored_stats;
  ignored.track(0, image0);
  ignored.track(100, image1, &ignored_stats, R_C1_C0);

  INFO("plain tracked " << plain_stats.tracked << ", aided " << aided_stats.tracked);
  CHECK(plain_stats.tracked < 90);
  CHECK(aided_stats.tracked >= 120);
  CHECK(ignored_stats.tracked == plain_stats.tracked);
  const std::vector<double> errors = trackErrors(a0, a1, mapOf(0.0, {0.0, 0.0}), mapOf(a, shift));
  REQUIRE(static_cast<int>(errors.size()) == aided_stats.tracked);
  // Translational KLT under a 10 deg roll: ~0.1 px per degree (docs/frontend.md).
  CHECK(percentile(errors, 0.5) < 1.0);
  CHECK(percentile(errors, 0.95) < 1.5);
}

TEST_CASE("FeatureTracker: caller-predicted positions start the search, a wrong-sized prediction is ignored",
          "[frontend][rotation]") {
  // The same 10 deg roll as above, with two pyramid levels: the exact
  // predicted positions (from the true map between the views) keep the tracks.
  const double a = 10.0 * kDeg;
  FrontendOptions options;
  options.klt_pyramid_levels = 1;
  const cv::Mat image0 = view(0.0, {0.0, 0.0}), image1 = view(a, {0.0, 0.0});
  const cv::Matx23d M0 = mapOf(0.0, {0.0, 0.0}), M1 = mapOf(a, {0.0, 0.0});

  FeatureTracker predicted(options, syntheticCamera());
  const FeatureFrame f0 = predicted.track(0, image0);
  std::vector<cv::Point2f> uv1;
  for (const FeatureObservation& f : f0.features)
    uv1.emplace_back(mapBetweenViews(M0, M1, cv::Point2d(f.uv.x(), f.uv.y())));
  TrackingStats s;
  predicted.trackPredicted(100, image1, uv1, &s);

  FeatureTracker wrong(options, syntheticCamera());
  wrong.track(0, image0);
  TrackingStats s_wrong;
  uv1.pop_back();
  wrong.trackPredicted(100, image1, uv1, &s_wrong);

  FeatureTracker plain(options, syntheticCamera());
  plain.track(0, image0);
  TrackingStats s_plain;
  plain.track(100, image1, &s_plain);

  INFO("predicted " << s.tracked << ", wrong-sized " << s_wrong.tracked << ", plain " << s_plain.tracked);
  CHECK(s.tracked >= 120);
  CHECK(s_wrong.tracked == s_plain.tracked);
  CHECK(s_plain.tracked < 90);
}

TEST_CASE("frontend KLT and RANSAC keys from the config: each changes what the tracker keeps", "[frontend][config][keys]") {
  using test::frontendOptionsFrom;
  const cv::Point2d small(3.37, -2.61), keyframe(-22.6, 14.3);
  const ShiftTracked base = trackShift(FrontendOptions{}, small);
  REQUIRE(base.stats.tracked >= 140);
  REQUIRE(base.median_error_px < 0.02);
  // The pyramid carries keyframe-sized motion; without it the window is lost.
  CHECK(trackShift(frontendOptionsFrom("klt_pyramid_levels: 0"), keyframe).stats.tracked <
        0.5 * trackShift(FrontendOptions{}, keyframe).stats.tracked);
  // A larger window averages more pixels: a smaller error (and a 5 px one a larger).
  CHECK(trackShift(frontendOptionsFrom("klt_window_px: 31"), small).median_error_px < 0.7 * base.median_error_px);
  CHECK(trackShift(frontendOptionsFrom("klt_window_px: 5"), small).median_error_px > 2.0 * base.median_error_px);
  // On the full image alone 3 px need several Gauss-Newton steps: one, or
  // stopping at 2 px updates, leaves the features where the FB check fails.
  const ShiftTracked one_step = trackShift(frontendOptionsFrom("klt_pyramid_levels: 0\nklt_max_iterations: 1"), small);
  CHECK(one_step.stats.lost_fb > 100);
  const ShiftTracked coarse = trackShift(frontendOptionsFrom("klt_pyramid_levels: 0\nklt_epsilon: 2"), small);
  CHECK(coarse.stats.lost_fb > 50);
  CHECK(trackShift(frontendOptionsFrom("klt_pyramid_levels: 0"), small).stats.lost_fb == 0);
  // A forward-backward limit below the tracking noise drops good tracks.
  CHECK(base.stats.lost_fb == 0);
  CHECK(trackShift(frontendOptionsFrom("fb_threshold_px: 0.001"), small).stats.lost_fb > 15);
  // RANSAC: a threshold below the tracking noise rejects good tracks (0.005
  // px: 79; at 0.01 px the LO refit keeps all but 26). ransac_confidence:
  // ransac_outlier_rejector_test.cpp (on this planar scene the LO refit
  // gives the same tracks at any confidence).
  CHECK(base.stats.lost_ransac == 0);
  CHECK(trackShift(frontendOptionsFrom("ransac_threshold_px: 0.005"), small).stats.lost_ransac > 30);
  // (ransac_model: "a patch moving against the scene" above; klt_predict_rotation:
  // "the gyro-predicted rotation keeps tracks"; mask_path: tools/sensor_pipeline_mask_test.cpp.)
}
