#include <catch2/catch.hpp>

#include <opencv2/features2d.hpp>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "frontend/grid_detector.h"
#include "support/frontend_config.h"
#include "support/synthetic_image.h"

using namespace skidvio;
using namespace skidvio::test;

namespace {

cv::Mat richImage() {
  static const cv::Mat image =
      AnalyticTexture(640.0, 400.0, 21u, 300).render(viewMap(0.0, {0.0, 0.0}, {0.0, 0.0}), syntheticViewSize());
  return image;
}

std::vector<int> perCell(const GridDetector& d, const std::vector<cv::Point2f>& a,
                         const std::vector<cv::Point2f>& b = {}) {
  std::vector<int> count(static_cast<std::size_t>(d.numCells()), 0);
  for (const auto& p : a) ++count[static_cast<std::size_t>(d.cellOf(p))];
  for (const auto& p : b) ++count[static_cast<std::size_t>(d.cellOf(p))];
  return count;
}

double closestPair(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b, bool same) {
  double best = 1e9;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = same ? i + 1 : 0; j < b.size(); ++j) best = std::min(best, cv::norm(a[i] - b[j]));
  return best;
}

}  // namespace

TEST_CASE("GridDetector: corners spread over the grid, apart from each other", "[frontend]") {
  const FrontendOptions options;  // 150 features, 5 x 8 cells: at most 4 a cell
  GridDetector detector(options, 640, 400);
  REQUIRE(detector.cellCapacity() == 4);
  const std::vector<cv::Point2f> corners = detector.detect(richImage(), {});
  CHECK(static_cast<int>(corners.size()) == options.num_features);

  const std::vector<int> count = perCell(detector, corners);
  int used = 0;
  for (int c : count) {
    CHECK(c <= detector.cellCapacity());
    used += c > 0;
  }
  CHECK(used >= 36);  // of 40: the features cover the whole image
  CHECK(closestPair(corners, corners, true) >= options.min_distance_px);
  for (const auto& p : corners) {
    CHECK(p.x >= options.border_px);
    CHECK(p.y >= options.border_px);
    CHECK(p.x <= 639 - options.border_px);
    CHECK(p.y <= 399 - options.border_px);
  }
}

TEST_CASE("GridDetector: tops up around existing tracks", "[frontend]") {
  const FrontendOptions options;
  GridDetector detector(options, 640, 400);
  // 60 existing tracks, 4 of them filling cell (0, 0).
  std::vector<cv::Point2f> existing = {{10, 10}, {40, 10}, {10, 40}, {40, 40}};
  for (int i = 0; i < 56; ++i) existing.emplace_back(100.0f + 9.0f * i, 200.0f + (i % 2) * 40.0f);
  const std::vector<cv::Point2f> fresh = detector.detect(richImage(), existing);
  CHECK(fresh.size() == 90u);  // exactly up to num_features
  CHECK(closestPair(fresh, existing, false) >= options.min_distance_px);
  for (const auto& p : fresh) CHECK(detector.cellOf(p) != 0);  // the full cell gets nothing new
  // New corners only fill cells up to their capacity, counting the tracks.
  const std::vector<int> old_count = perCell(detector, existing), new_count = perCell(detector, fresh);
  for (std::size_t c = 0; c < old_count.size(); ++c)
    CHECK(new_count[c] <= std::max(detector.cellCapacity() - old_count[c], 0));

  // Enough tracks: nothing to detect.
  std::vector<cv::Point2f> many(150, cv::Point2f(320, 200));
  CHECK(detector.detect(richImage(), many).empty());
}

TEST_CASE("GridDetector: a low-contrast region gets features from the second pass", "[frontend]") {
  // Right half at a tenth of the contrast: FAST at threshold 20 finds nothing there.
  cv::Mat image = richImage().clone();
  cv::Mat right = image(cv::Rect(320, 0, 320, 400));
  right.convertTo(right, CV_8U, 0.1, 115.0);

  FrontendOptions options;
  const auto countRight = [](const std::vector<cv::Point2f>& corners) {
    int n = 0;
    for (const auto& p : corners) n += p.x >= 320.0f;
    return n;
  };
  options.fast_min_threshold = options.fast_threshold;  // no second pass
  const std::vector<cv::Point2f> single = GridDetector(options, 640, 400).detect(image, {});
  CHECK(countRight(single) == 0);
  CHECK(single.size() <= 80u);  // the left half's 20 cells hold at most 80

  options.fast_min_threshold = 3;
  const std::vector<cv::Point2f> both = GridDetector(options, 640, 400).detect(image, {});
  CHECK(countRight(both) >= 50);
  CHECK(both.size() >= 140u);
}

TEST_CASE("GridDetector: honours the usable mask", "[frontend]") {
  cv::Mat usable(400, 640, CV_8UC1, cv::Scalar(255));
  usable(cv::Rect(200, 250, 440, 150)).setTo(0);  // the robot's body, bottom right
  const FrontendOptions options;
  GridDetector detector(options, 640, 400);
  const std::vector<cv::Point2f> corners = detector.detect(richImage(), {}, usable);
  CHECK(corners.size() >= 100u);
  for (const auto& p : corners) CHECK_FALSE((p.x >= 199.5f && p.y >= 249.5f));
}

TEST_CASE("GridDetector: bad arguments", "[frontend]") {
  const FrontendOptions options;
  GridDetector detector(options, 640, 400);
  CHECK_THROWS_AS(detector.detect(cv::Mat(400, 641, CV_8UC1, cv::Scalar(0)), {}), std::invalid_argument);
  CHECK_THROWS_AS(detector.detect(richImage(), {}, cv::Mat(10, 10, CV_8UC1)), std::invalid_argument);
  FrontendOptions bad;
  bad.grid_rows = 0;
  CHECK_THROWS_AS(GridDetector(bad, 640, 400), std::invalid_argument);
  CHECK_THROWS_AS(GridDetector(options, 0, 400), std::invalid_argument);
  // A blank image has no corners.
  CHECK(detector.detect(cv::Mat(400, 640, CV_8UC1, cv::Scalar(90)), {}).empty());
}

namespace {

/// The detector's rule with FAST over the whole image: the reference the
/// cell-by-cell scan must reproduce exactly.
std::vector<cv::Point2f> wholeImageReference(const FrontendOptions& options, const GridDetector& grid,
                                             const cv::Mat& image, const std::vector<cv::Point2f>& existing) {
  std::vector<int> count = perCell(grid, existing);
  std::vector<cv::Point2f> taken = existing, out;
  const int wanted = options.num_features - static_cast<int>(existing.size());
  for (const int threshold : {options.fast_threshold, options.fast_min_threshold}) {
    if (static_cast<int>(out.size()) >= wanted) break;
    std::vector<cv::KeyPoint> kps;
    cv::FAST(image, kps, threshold, true);
    std::sort(kps.begin(), kps.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
      if (a.response != b.response) return a.response > b.response;
      return a.pt.y != b.pt.y ? a.pt.y < b.pt.y : a.pt.x < b.pt.x;
    });
    for (const cv::KeyPoint& kp : kps) {
      if (static_cast<int>(out.size()) >= wanted) break;
      const cv::Point2f p = kp.pt;
      const double b = options.border_px;
      if (p.x < b || p.y < b || p.x > image.cols - 1 - b || p.y > image.rows - 1 - b) continue;
      int& c = count[static_cast<std::size_t>(grid.cellOf(p))];
      if (c >= grid.cellCapacity() || closestPair({p}, taken, false) < options.min_distance_px) continue;
      ++c;
      taken.push_back(p);
      out.push_back(p);
    }
  }
  return out;
}

}  // namespace

TEST_CASE("GridDetector: scanning only the open cells finds what FAST over the whole image finds", "[frontend]") {
  // A grid whose cell edges fall between pixels (640 / 9, 400 / 7), a
  // low-contrast half for the second pass, and tracks filling some cells.
  cv::Mat image = richImage().clone();
  cv::Mat right = image(cv::Rect(320, 0, 320, 400));
  right.convertTo(right, CV_8U, 0.25, 95.0);
  FrontendOptions options;
  options.grid_rows = 7;
  options.grid_cols = 9;
  options.num_features = 200;
  options.min_distance_px = 9.0;
  GridDetector detector(options, 640, 400);
  std::vector<cv::Point2f> existing;
  for (int i = 0; i < 30; ++i) existing.emplace_back(12.0f + 21.0f * i, 60.0f + 170.0f * (i % 2));

  const std::vector<cv::Point2f> expected = wholeImageReference(options, detector, image, existing);
  const std::vector<cv::Point2f> got = detector.detect(image, existing);
  REQUIRE(expected.size() >= 150u);
  REQUIRE(got.size() == expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    INFO("corner " << i);
    CHECK(got[i] == expected[i]);
  }
}

TEST_CASE("GridDetector keys from the config: count, thresholds, grid, spacing and border", "[frontend][config][keys]") {
  using test::frontendOptionsFrom;
  auto detect = [](const FrontendOptions& o) { return GridDetector(o, 640, 400).detect(richImage(), {}); };
  const std::vector<cv::Point2f> base = detect(FrontendOptions{});
  REQUIRE(base.size() == 150u);
  CHECK(detect(frontendOptionsFrom("num_features: 60")).size() == 60u);

  // The grid: capacity ceil(150 / cells); a 2 x 2 grid takes 38 a cell.
  const FrontendOptions coarse = frontendOptionsFrom("grid_rows: 2\ngrid_cols: 2");
  GridDetector coarse_detector(coarse, 640, 400);
  CHECK(coarse_detector.numCells() == 4);
  CHECK(coarse_detector.cellCapacity() == 38);
  CHECK(GridDetector(frontendOptionsFrom("grid_rows: 10\ngrid_cols: 3"), 640, 400).numCells() == 30);

  // Spacing and border.
  CHECK(closestPair(base, base, true) < 40.0);
  const std::vector<cv::Point2f> apart = detect(frontendOptionsFrom("min_distance_px: 40"));
  CHECK(closestPair(apart, apart, true) >= 40.0);
  auto nearestEdge = [](const std::vector<cv::Point2f>& corners) {
    double d = 1e9;
    for (const auto& p : corners) d = std::min({d, double(p.x), double(p.y), 639.0 - p.x, 399.0 - p.y});
    return d;
  };
  CHECK(nearestEdge(base) < 20.0);
  CHECK(nearestEdge(detect(frontendOptionsFrom("border_px: 50"))) >= 50.0);

  // The FAST threshold: a low-contrast half has no corners at 20, some at 4
  // (one pass each: fast_min_threshold equal to it; the second pass has its own case above).
  cv::Mat image = richImage().clone();
  cv::Mat right = image(cv::Rect(320, 0, 320, 400));
  right.convertTo(right, CV_8U, 0.1, 115.0);
  auto countRight = [&](const FrontendOptions& o) {
    int n = 0;
    for (const auto& p : GridDetector(o, 640, 400).detect(image, {})) n += p.x >= 320.0f;
    return n;
  };
  CHECK(countRight(frontendOptionsFrom("fast_threshold: 20\nfast_min_threshold: 20")) == 0);
  CHECK(countRight(frontendOptionsFrom("fast_threshold: 4\nfast_min_threshold: 4")) >= 50);
}
