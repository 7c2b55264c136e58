#include <catch2/catch.hpp>

#include <opencv2/video/tracking.hpp>

#include <random>
#include <stdexcept>
#include <vector>

#include "frontend/image_pyramid.h"
#include "support/synthetic_image.h"

using namespace skidvio;
using namespace skidvio::test;

namespace {

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

/// `m` widened by `border` px on each side (a view of its buffer).
cv::Mat withBorder(const cv::Mat& m, int border) {
  cv::Mat out = m;
  out.adjustROI(border, border, border, border);
  return out;
}

/// Our pyramid equals cv::buildOpticalFlowPyramid's with derivatives, as
/// the old KltTracker built it: same levels, images (with their window-wide
/// reflected borders) and Scharr derivatives (zero borders).
void checkSameAsOpenCv(ImagePyramid& ours, const cv::Mat& grey, int max_level, int window_px) {
  ours.build(grey, max_level, window_px);
  std::vector<cv::Mat> theirs;
  const int top = cv::buildOpticalFlowPyramid(grey, theirs, cv::Size(window_px, window_px), max_level, true,
                                              cv::BORDER_REFLECT_101, cv::BORDER_CONSTANT, false);
  INFO(grey.cols << " x " << grey.rows << " px, max level " << max_level << ", window " << window_px);
  REQUIRE(ours.levels() == top + 1);
  for (int level = 0; level < ours.levels(); ++level) {
    INFO("level " << level);
    CHECK(same(withBorder(ours.image(level), window_px), withBorder(theirs[2 * level], window_px)));
    cv::Mat gradients[2];
    cv::split(withBorder(theirs[2 * level + 1], window_px), gradients);
    CHECK(same(withBorder(ours.dx(level), window_px), gradients[0]));
    CHECK(same(withBorder(ours.dy(level), window_px), gradients[1]));
  }
}

cv::Mat noise(cv::Size size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> grey(0, 255);
  cv::Mat out(size, CV_8UC1);
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) out.at<unsigned char>(y, x) = static_cast<unsigned char>(grey(rng));
  return out;
}

}  // namespace

TEST_CASE("ImagePyramid: the levels, borders and Scharr derivatives of cv::buildOpticalFlowPyramid", "[frontend]") {
  const AnalyticTexture texture(1000.0, 800.0, 7u, 900);
  const cv::Mat view = texture.render(viewMap(0.1, {150.0, 180.0}, syntheticPrincipalPoint()), syntheticViewSize());
  ImagePyramid pyramid;
  checkSameAsOpenCv(pyramid, view, 4, 15);
  checkSameAsOpenCv(pyramid, view, 4, 15);  // rebuilt in the same buffers
  // Odd sizes (pyrDown's last column and row reflect differently), the
  // level count cut by the window, saturated noise, other windows. The
  // crops are copies: OpenCV's level-0 border of a view into a larger image
  // shows the pixels around it, ours always reflects the image itself.
  checkSameAsOpenCv(pyramid, view(cv::Rect(3, 5, 401, 237)).clone(), 4, 15);
  checkSameAsOpenCv(pyramid, view(cv::Rect(0, 0, 97, 61)).clone(), 6, 9);
  checkSameAsOpenCv(pyramid, noise(cv::Size(173, 129), 3u), 3, 21);
  checkSameAsOpenCv(pyramid, noise(cv::Size(64, 48), 4u), 2, 5);
  checkSameAsOpenCv(pyramid, cv::Mat(50, 70, CV_8UC1, cv::Scalar(255)), 3, 7);
  checkSameAsOpenCv(pyramid, view, 0, 31);
  checkSameAsOpenCv(pyramid, view, 4, 15);  // back to the first size
}

TEST_CASE("ImagePyramid: clear forgets the image, bad input is rejected", "[frontend]") {
  ImagePyramid pyramid;
  CHECK(pyramid.empty());
  pyramid.build(cv::Mat(40, 60, CV_8UC1, cv::Scalar(9)), 3, 7);
  CHECK(pyramid.levels() == 3);  // 60 x 40, 30 x 20, 15 x 10: 8 x 5 would be no taller than the window
  pyramid.clear();
  CHECK(pyramid.empty());
  CHECK_THROWS_AS(pyramid.build(cv::Mat(40, 60, CV_8UC3), 2, 7), std::invalid_argument);
  CHECK_THROWS_AS(pyramid.build(cv::Mat(40, 60, CV_8UC1), 2, 2), std::invalid_argument);
  CHECK_THROWS_AS(pyramid.build(cv::Mat(40, 60, CV_8UC1), -1, 7), std::invalid_argument);
}
