#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/camera_model.h"
#include "core/so3.h"
#include "frontend/ransac_outlier_rejector.h"

using namespace skidvio;

namespace {

CameraIntrinsics strongRadtan() {
  CameraIntrinsics k;
  k.distortion = DistortionModel::kRadtan;
  k.fx = 380.0;
  k.fy = 395.0;
  k.cx = 330.0;
  k.cy = 205.0;
  k.width = 640;
  k.height = 400;
  k.distortion_coeffs = {-0.42, 0.18, 2.5e-3, -1.8e-3};
  return k;
}

CameraIntrinsics withoutDistortion(CameraIntrinsics k) {
  k.distortion_coeffs = {0.0, 0.0, 0.0, 0.0};
  return k;
}

/// Pixel pairs of random 3D points (2 to 12 m in front) seen from two camera
/// poses, with Gaussian pixel noise.
struct PairSet {
  std::vector<cv::Point2f> prev, next;
};

PairSet makePairs(const CameraModel& camera, int n, unsigned seed, double noise_px) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), depth(2.0, 12.0);
  std::normal_distribution<double> noise(0.0, noise_px);
  // Camera 2 in camera 1: turned 4 deg about an oblique axis, moved 0.3 m sideways and forward.
  Pose T_C1_C2;
  T_C1_C2.R = Exp(Vec3(0.02, 0.06, 0.03));
  T_C1_C2.p = Vec3(0.25, -0.05, 0.15);
  const Pose T_C2_C1 = T_C1_C2.inverse();
  PairSet pairs;
  while (static_cast<int>(pairs.prev.size()) < n) {
    const double z = depth(rng);
    const Vec3 p_C1(unit(rng) * 0.9 * z, unit(rng) * 0.6 * z, z);
    const std::optional<Vec2> a = camera.project(p_C1);
    const std::optional<Vec2> b = camera.project(T_C2_C1 * p_C1);
    if (!a || !b || !camera.inImage(*a, 5.0) || !camera.inImage(*b, 5.0)) continue;
    pairs.prev.emplace_back(static_cast<float>(a->x() + noise(rng)), static_cast<float>(a->y() + noise(rng)));
    pairs.next.emplace_back(static_cast<float>(b->x() + noise(rng)), static_cast<float>(b->y() + noise(rng)));
  }
  return pairs;
}

int count(const RansacResult& r, RansacStatus s) {
  return static_cast<int>(std::count(r.status.begin(), r.status.end(), s));
}

}  // namespace

TEST_CASE("RansacOutlierRejector: swapped pairs are rejected, the rest kept", "[frontend]") {
  const std::shared_ptr<const CameraModel> camera = makeCamera(strongRadtan());
  for (OutlierRejectionModel model : {OutlierRejectionModel::kEssential, OutlierRejectionModel::kFundamental}) {
    INFO((model == OutlierRejectionModel::kEssential ? "essential" : "fundamental"));
    FrontendOptions options;
    options.ransac_model = model;
    RansacOutlierRejector rejector(options, camera);
    CHECK(rejector.thresholdNormalized() == Approx(1.0 / 387.5));

    PairSet pairs = makePairs(*camera, 150, 3u, 0.2);
    // Outliers: the next positions of 15 pairs (every 10th with its neighbour) swapped.
    std::vector<bool> outlier(pairs.prev.size(), false);
    for (std::size_t i = 0; i + 1 < pairs.prev.size(); i += 10) {
      if (cv::norm(pairs.next[i] - pairs.next[i + 1]) < 20.0) continue;  // a swap must move them
      std::swap(pairs.next[i], pairs.next[i + 1]);
      outlier[i] = outlier[i + 1] = true;
    }
    const RansacResult result = rejector.classify(pairs.prev, pairs.next);
    REQUIRE(result.model_fitted);
    int missed = 0, false_rejections = 0;
    for (std::size_t i = 0; i < outlier.size(); ++i) {
      if (outlier[i] && result.status[i] == RansacStatus::kInlier) ++missed;
      if (!outlier[i] && result.status[i] != RansacStatus::kInlier) ++false_rejections;
    }
    // A swapped pair may land on its epipolar line by chance; rarely. Plain
    // RANSAC scores the minimal-sample model, so a few noisy inliers (0.2 px)
    // fall beyond the 1 px threshold.
    INFO("missed " << missed << ", false rejections " << false_rejections);
    CHECK(missed <= 1);
    CHECK(false_rejections <= 4);
    CHECK(count(result, RansacStatus::kUndistortFailed) == 0);
  }
}

TEST_CASE("RansacOutlierRejector: the lens distortion is undone before the fit", "[frontend]") {
  // The same pixels classified with a camera model that ignores the strong
  // barrel distortion: the epipolar geometry no longer fits and many true
  // pairs are rejected. With the right model nearly none are.
  const std::shared_ptr<const CameraModel> camera = makeCamera(strongRadtan());
  const std::shared_ptr<const CameraModel> pinhole = makeCamera(withoutDistortion(strongRadtan()));
  const PairSet pairs = makePairs(*camera, 150, 5u, 0.2);
  const FrontendOptions options;
  const RansacResult right = RansacOutlierRejector(options, camera).classify(pairs.prev, pairs.next);
  const RansacResult wrong = RansacOutlierRejector(options, pinhole).classify(pairs.prev, pairs.next);
  INFO("rejected with the right model " << count(right, RansacStatus::kOutlier) << ", with the wrong one "
                                        << count(wrong, RansacStatus::kOutlier));
  CHECK(count(right, RansacStatus::kOutlier) <= 4);
  CHECK(count(wrong, RansacStatus::kOutlier) >= 20);
}

TEST_CASE("RansacOutlierRejector: few pairs, model none and failed undistortion", "[frontend]") {
  const std::shared_ptr<const CameraModel> camera = makeCamera(strongRadtan());
  const FrontendOptions options;
  RansacOutlierRejector rejector(options, camera);

  // Fewer than kMinRansacPoints: nothing is fitted, nothing rejected (even a swap).
  PairSet few = makePairs(*camera, kMinRansacPoints - 1, 9u, 0.0);
  std::swap(few.next[0], few.next[1]);
  const RansacResult r_few = rejector.classify(few.prev, few.next);
  CHECK_FALSE(r_few.model_fitted);
  CHECK(count(r_few, RansacStatus::kInlier) == kMinRansacPoints - 1);

  // Model none keeps swapped pairs.
  FrontendOptions none = options;
  none.ransac_model = OutlierRejectionModel::kNone;
  PairSet many = makePairs(*camera, 60, 11u, 0.0);
  std::swap(many.next[0], many.next[30]);
  const RansacResult r_none = RansacOutlierRejector(none, camera).classify(many.prev, many.next);
  CHECK_FALSE(r_none.model_fitted);
  CHECK(count(r_none, RansacStatus::kInlier) == 60);

  // A pixel beyond the fold of a lens polynomial (k1 = -0.5 folds at a
  // distorted radius of 0.54, ~200 px here) has no normalized coordinates:
  // that pair is marked, the others are still classified.
  CameraIntrinsics folding = withoutDistortion(strongRadtan());
  folding.distortion_coeffs[0] = -0.5;
  const std::shared_ptr<const CameraModel> folding_camera = makeCamera(folding);
  PairSet with_bad = makePairs(*folding_camera, 40, 13u, 0.0);
  with_bad.next[7] = cv::Point2f(630.0f, 395.0f);  // image corner, ~350 px from the centre
  REQUIRE_FALSE(folding_camera->undistort(Vec2(630.0, 395.0)));
  const RansacResult r_bad = RansacOutlierRejector(options, folding_camera).classify(with_bad.prev, with_bad.next);
  CHECK(r_bad.status[7] == RansacStatus::kUndistortFailed);
  CHECK(r_bad.model_fitted);
  CHECK(count(r_bad, RansacStatus::kInlier) >= 38);

  CHECK_THROWS_AS(rejector.classify(few.prev, many.next), std::invalid_argument);
  CHECK_THROWS_AS(RansacOutlierRejector(options, nullptr), std::invalid_argument);
}

TEST_CASE("RansacOutlierRejector: planted outliers are rejected, nearly as the true geometry rejects them",
          "[frontend]") {
  // Random displacements of 3-40 px on 20 % and 45 % of the pairs, ten seeds
  // each. Reference: the classification by the true essential matrix with
  // the same Sampson threshold (an outlier displaced along its epipolar line
  // cannot be found). Measured: 20 %: 294 outliers, missed 21 (true E 19),
  // false rejections 26 (true E 14); 45 %: 714, missed 53 (48), 17 (6). The
  // rejector before issue 21 (cv::findEssentialMat, the same LO refit): 20
  // and 22, 55 and 18.
  const std::shared_ptr<const CameraModel> camera = makeCamera(strongRadtan());
  const FrontendOptions options;
  RansacOutlierRejector rejector(options, camera);
  FrontendOptions hasty = options;  // stops after the first model at these ratios
  hasty.ransac_confidence = 0.01;
  RansacOutlierRejector hasty_rejector(hasty, camera);
  Pose T_C1_C2;  // as in makePairs
  T_C1_C2.R = Exp(Vec3(0.02, 0.06, 0.03));
  T_C1_C2.p = Vec3(0.25, -0.05, 0.15);
  const Pose T_C2_C1 = T_C1_C2.inverse();
  const Mat3 E_true = skew(T_C2_C1.p) * T_C2_C1.R;  // x2^T E x1 = 0
  const double threshold2 = rejector.thresholdNormalized() * rejector.thresholdNormalized();
  for (double fraction : {0.2, 0.45}) {
    int missed = 0, false_rejections = 0, true_missed = 0, true_rejections = 0, outliers = 0, hasty_wrong = 0;
    for (unsigned seed = 1; seed <= 10; ++seed) {
      PairSet pairs = makePairs(*camera, 150, 100u + seed, 0.3);
      std::mt19937 rng(seed);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      std::vector<bool> outlier(pairs.prev.size(), false);
      for (std::size_t i = 0; i < pairs.prev.size(); ++i) {
        if (unit(rng) >= fraction) continue;
        const double r = 3.0 + 37.0 * unit(rng), angle = 2.0 * M_PI * unit(rng);
        cv::Point2f& p = pairs.next[i];
        p += cv::Point2f(static_cast<float>(r * std::cos(angle)), static_cast<float>(r * std::sin(angle)));
        p.x = std::clamp(p.x, 5.0f, 634.0f);
        p.y = std::clamp(p.y, 5.0f, 394.0f);
        outlier[i] = true;
        ++outliers;
      }
      const RansacResult result = rejector.classify(pairs.prev, pairs.next);
      REQUIRE(result.model_fitted);
      const RansacResult hasty_result = hasty_rejector.classify(pairs.prev, pairs.next);
      for (std::size_t i = 0; i < outlier.size(); ++i) {
        const Vec2 a = *camera->undistort(Vec2(pairs.prev[i].x, pairs.prev[i].y));
        const Vec2 b = *camera->undistort(Vec2(pairs.next[i].x, pairs.next[i].y));
        const Vec3 x1(a.x(), a.y(), 1.0), x2(b.x(), b.y(), 1.0);
        const Vec3 Ex1 = E_true * x1, Etx2 = E_true.transpose() * x2;
        const double e = x2.dot(Ex1);
        const bool fits = e * e <= threshold2 * (Ex1.head<2>().squaredNorm() + Etx2.head<2>().squaredNorm());
        const bool kept = result.status[i] == RansacStatus::kInlier;
        missed += outlier[i] && kept;
        false_rejections += !outlier[i] && !kept;
        true_missed += outlier[i] && fits;
        true_rejections += !outlier[i] && !fits;
        hasty_wrong += outlier[i] == (hasty_result.status[i] == RansacStatus::kInlier);
      }
    }
    INFO(fraction << ": " << outliers << " outliers; missed " << missed << " (true E " << true_missed
                  << "), false rejections " << false_rejections << " (true E " << true_rejections
                  << "); wrong at confidence 0.01: " << hasty_wrong);
    CHECK(missed <= true_missed + outliers / 100);
    CHECK(false_rejections <= 30);
    // ransac_confidence: stopping after the first model is far worse (measured 247 and 194 wrong).
    CHECK(hasty_wrong > 2 * (missed + false_rejections));
  }
}
