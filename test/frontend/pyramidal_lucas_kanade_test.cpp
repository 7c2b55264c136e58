#include <catch2/catch.hpp>

#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "frontend/grid_detector.h"
#include "frontend/pyramidal_lucas_kanade.h"
#include "support/synthetic_image.h"

using namespace skidvio;
using namespace skidvio::test;

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kIterations = 30;
constexpr double kEpsilon = 0.01;

const AnalyticTexture& texture() {
  static const AnalyticTexture t(1000.0, 800.0, 7u, 900);
  return t;
}

const cv::Point2d kOffset(180.0, 200.0);

cv::Matx23d mapOf(double angle_rad, const cv::Point2d& shift) {
  return viewMap(angle_rad, kOffset + shift, syntheticPrincipalPoint());
}

cv::Mat view(const cv::Matx23d& M) { return texture().render(M, syntheticViewSize()); }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Our tracks against cv::calcOpticalFlowPyrLK's (on cv::buildOpticalFlowPyramid
/// pyramids, errors asked for, as the old KltTracker called it).
struct Comparison {
  int points = 0, found_ours = 0, found_theirs = 0, status_differs = 0;
  double median_difference_px = 0.0, max_difference_px = 0.0;  ///< between the two, over points both found
  double median_error_ours_px = 0.0, median_error_theirs_px = 0.0;  ///< against the truth
};

Comparison compare(const cv::Mat& first, const cv::Mat& second, const std::vector<cv::Point2f>& points,
                   const std::vector<cv::Point2f>* start, int max_level, int window_px,
                   const std::vector<cv::Point2d>& truth = {}) {
  ImagePyramid a, b;
  a.build(first, max_level, window_px);
  b.build(second, max_level, window_px);
  PyramidalLucasKanade lucas_kanade(window_px, kIterations, kEpsilon);
  std::vector<cv::Point2f> ours = start ? *start : std::vector<cv::Point2f>();
  std::vector<unsigned char> found;
  lucas_kanade.track(a, b, points, ours, max_level, start != nullptr, found);

  std::vector<cv::Mat> pa, pb;
  const cv::Size window(window_px, window_px);
  cv::buildOpticalFlowPyramid(first, pa, window, max_level, true, cv::BORDER_REFLECT_101, cv::BORDER_CONSTANT, false);
  cv::buildOpticalFlowPyramid(second, pb, window, max_level, true, cv::BORDER_REFLECT_101, cv::BORDER_CONSTANT, false);
  std::vector<cv::Point2f> theirs = start ? *start : std::vector<cv::Point2f>();
  std::vector<unsigned char> status;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(pa, pb, points, theirs, status, err, window, max_level,
                           cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, kIterations, kEpsilon),
                           start ? cv::OPTFLOW_USE_INITIAL_FLOW : 0);

  Comparison c;
  c.points = static_cast<int>(points.size());
  std::vector<double> differences, errors_ours, errors_theirs;
  for (std::size_t i = 0; i < points.size(); ++i) {
    c.found_ours += found[i] ? 1 : 0;
    c.found_theirs += status[i] ? 1 : 0;
    if ((found[i] != 0) != (status[i] != 0)) ++c.status_differs;
    if (!found[i] || !status[i]) continue;
    differences.push_back(std::hypot(ours[i].x - theirs[i].x, ours[i].y - theirs[i].y));
    if (truth.empty()) continue;
    errors_ours.push_back(std::hypot(ours[i].x - truth[i].x, ours[i].y - truth[i].y));
    errors_theirs.push_back(std::hypot(theirs[i].x - truth[i].x, theirs[i].y - truth[i].y));
  }
  c.median_difference_px = median(differences);
  if (!differences.empty()) c.max_difference_px = *std::max_element(differences.begin(), differences.end());
  c.median_error_ours_px = median(errors_ours);
  c.median_error_theirs_px = median(errors_theirs);
  return c;
}

std::vector<cv::Point2f> cornersOf(const cv::Mat& grey) {
  GridDetector detector(FrontendOptions{}, grey.cols, grey.rows);
  return detector.detect(grey, {});
}

std::vector<cv::Point2d> mapped(const cv::Matx23d& M1, const cv::Matx23d& M2, const std::vector<cv::Point2f>& points) {
  std::vector<cv::Point2d> out;
  for (const cv::Point2f& p : points) out.push_back(mapBetweenViews(M1, M2, cv::Point2d(p.x, p.y)));
  return out;
}

void report(const Comparison& c) {
  WARN(c.points << " points, found " << c.found_ours << " (ours) / " << c.found_theirs << " (OpenCV), status differs "
                << c.status_differs << ", difference median " << c.median_difference_px << " max "
                << c.max_difference_px << " px, median error " << c.median_error_ours_px << " / "
                << c.median_error_theirs_px << " px");
}

}  // namespace

TEST_CASE("PyramidalLucasKanade: the tracks of cv::calcOpticalFlowPyrLK on shifts and rotations",
          "[frontend][klt]") {
  const cv::Matx23d M1 = mapOf(0.0, {0.0, 0.0});
  const cv::Mat first = view(M1);
  const std::vector<cv::Point2f> points = cornersOf(first);
  REQUIRE(points.size() > 100);
  struct Motion {
    double angle_rad;
    cv::Point2d shift;
  };
  // Subpixel, tens of px (found only through the pyramid), rolled.
  for (const Motion& m : {Motion{0.0, {2.3, -1.7}}, Motion{0.0, {23.6, 11.2}}, Motion{3.0 * kDeg, {5.2, 3.1}},
                          Motion{-6.0 * kDeg, {-14.0, 8.5}}}) {
    const cv::Matx23d M2 = mapOf(m.angle_rad, m.shift);
    const cv::Mat second = view(M2);
    // The default window and low-cpu's (11 px, 3 levels), a wide one.
    for (const auto& [window_px, max_level] : {std::pair{15, 4}, std::pair{11, 3}, std::pair{21, 2}}) {
      INFO("roll " << m.angle_rad / kDeg << " deg, shift " << m.shift << ", window " << window_px << " px");
      const Comparison c = compare(first, second, points, nullptr, max_level, window_px, mapped(M1, M2, points));
      report(c);
      CHECK(c.found_ours > 0.7 * c.points);
      CHECK(c.status_differs <= 2);
      CHECK(c.median_difference_px < 0.01);
      CHECK(c.max_difference_px < 0.01);  // ~0.001 px: the same arithmetic but for float sums' order
      CHECK(c.median_error_ours_px < c.median_error_theirs_px + 0.01);
    }
  }
}

TEST_CASE("PyramidalLucasKanade: started at given positions on few levels, as the backward check runs",
          "[frontend][klt]") {
  const cv::Matx23d M1 = mapOf(0.0, {0.0, 0.0}), M2 = mapOf(1.0 * kDeg, {4.4, -2.9});
  const cv::Mat first = view(M1), second = view(M2);
  const std::vector<cv::Point2f> points = cornersOf(first);
  const std::vector<cv::Point2d> truth = mapped(M1, M2, points);
  std::vector<cv::Point2f> start;  // 1-2 px off the truth
  for (std::size_t i = 0; i < truth.size(); ++i)
    start.emplace_back(static_cast<float>(truth[i].x + 1.5 * std::cos(0.7 * i)),
                       static_cast<float>(truth[i].y + 1.5 * std::sin(0.7 * i)));
  for (int max_level : {0, 1, 3}) {
    INFO("max level " << max_level);
    const Comparison c = compare(first, second, points, &start, max_level, 15, truth);
    report(c);
    CHECK(c.found_ours > 0.8 * c.points);
    CHECK(c.status_differs <= 2);
    CHECK(c.median_difference_px < 0.01);
  }
}

TEST_CASE("PyramidalLucasKanade: points at and past the image edge, textureless patches fail as in OpenCV",
          "[frontend][klt]") {
  const cv::Mat first = view(mapOf(0.0, {0.0, 0.0})), second = view(mapOf(0.0, {6.0, -4.0}));
  std::vector<cv::Point2f> points;
  for (float x : {-30.f, -9.f, -1.f, 0.f, 3.f, 7.f, 320.f, 632.f, 639.f, 646.f, 660.f})
    for (float y : {-25.f, -2.f, 0.f, 5.f, 200.f, 394.f, 399.f, 407.f, 430.f}) points.emplace_back(x, y);
  const Comparison edge = compare(first, second, points, nullptr, 3, 15);
  report(edge);
  CHECK(edge.found_ours < edge.points);
  CHECK(edge.status_differs == 0);
  CHECK(edge.median_difference_px < 0.01);

  const cv::Mat flat(syntheticViewSize(), CV_8UC1, cv::Scalar(128));
  const Comparison textureless =
      compare(flat, flat, {cv::Point2f(100.f, 100.f), cv::Point2f(400.5f, 250.25f)}, nullptr, 3, 15);
  CHECK(textureless.found_ours == 0);
  CHECK(textureless.found_theirs == 0);
}

TEST_CASE("PyramidalLucasKanade: unusable options and pyramids are rejected", "[frontend][klt]") {
  CHECK_THROWS_AS(PyramidalLucasKanade(14, 30, 0.01), std::invalid_argument);
  CHECK_THROWS_AS(PyramidalLucasKanade(1, 30, 0.01), std::invalid_argument);
  CHECK_THROWS_AS(PyramidalLucasKanade(15, 0, 0.01), std::invalid_argument);
  CHECK_THROWS_AS(PyramidalLucasKanade(15, 30, 0.0), std::invalid_argument);
  PyramidalLucasKanade lucas_kanade(15, 30, 0.01);
  ImagePyramid a, b, other_window;
  a.build(cv::Mat(100, 120, CV_8UC1, cv::Scalar(0)), 2, 15);
  b.build(cv::Mat(100, 121, CV_8UC1, cv::Scalar(0)), 2, 15);
  other_window.build(cv::Mat(100, 120, CV_8UC1, cv::Scalar(0)), 2, 9);
  std::vector<cv::Point2f> to;
  std::vector<unsigned char> found;
  const std::vector<cv::Point2f> from = {cv::Point2f(50.f, 50.f)};
  CHECK_THROWS_AS(lucas_kanade.track(a, b, from, to, 2, false, found), std::invalid_argument);
  CHECK_THROWS_AS(lucas_kanade.track(a, other_window, from, to, 2, false, found), std::invalid_argument);
  CHECK_THROWS_AS(lucas_kanade.track(a, ImagePyramid(), from, to, 2, false, found), std::invalid_argument);
  CHECK_THROWS_AS(lucas_kanade.track(a, a, from, to, 2, true, found), std::invalid_argument);  // no starts
}
