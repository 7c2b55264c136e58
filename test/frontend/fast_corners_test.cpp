#include <catch2/catch.hpp>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "frontend/fast_corners.h"
#include "support/synthetic_image.h"

using namespace skidvio;
using namespace skidvio::test;

namespace {

using Corner = std::tuple<float, float, float, float>;  // x, y, response, size

std::vector<Corner> sorted(const std::vector<cv::KeyPoint>& keypoints) {
  std::vector<Corner> out;
  for (const cv::KeyPoint& k : keypoints) out.emplace_back(k.pt.x, k.pt.y, k.response, k.size);
  std::sort(out.begin(), out.end());
  return out;
}

/// Our corners equal cv::FAST's (with non-maximum suppression) on `image`.
void checkSameAsOpenCv(FastCorners& fast, const cv::Mat& image, int threshold) {
  std::vector<cv::KeyPoint> ours, theirs;
  fast.detect(image, threshold, ours);
  cv::FAST(image, theirs, threshold, /*nonmaxSuppression=*/true);
  INFO(image.cols << " x " << image.rows << " px, threshold " << threshold << ": " << theirs.size() << " corners");
  CHECK(sorted(ours) == sorted(theirs));
}

cv::Mat noise(int rows, int cols, unsigned seed, int lo, int hi) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> grey(lo, hi);
  cv::Mat image(rows, cols, CV_8UC1);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) image.at<unsigned char>(r, c) = static_cast<unsigned char>(grey(rng));
  return image;
}

}  // namespace

TEST_CASE("FastCorners finds cv::FAST's corners and scores", "[frontend]") {
  FastCorners fast;  // one object throughout: its kept buffers must not leak between images
  const cv::Mat texture = AnalyticTexture(640.0, 400.0, 21u, 300).render(viewMap(0.0, {0.0, 0.0}, {0.0, 0.0}),
                                                                         syntheticViewSize());
  SECTION("a textured view, every threshold the options allow") {
    for (int threshold : {1, 2, 5, 8, 20, 50, 100, 200, 254, 255}) checkSameAsOpenCv(fast, texture, threshold);
  }
  SECTION("image regions (ROIs), as the grid detector scans them") {
    for (const cv::Rect& r : {cv::Rect(0, 0, 640, 400), cv::Rect(76, 76, 168, 88), cv::Rect(396, 316, 244, 84),
                              cv::Rect(0, 0, 7, 7), cv::Rect(5, 9, 8, 300), cv::Rect(100, 50, 19, 23)})
      for (int threshold : {8, 20}) checkSameAsOpenCv(fast, texture(r), threshold);
  }
  SECTION("noise, saturated and flat images, odd sizes") {
    unsigned seed = 1;
    for (const cv::Size& size : {cv::Size(7, 7), cv::Size(8, 6), cv::Size(6, 8), cv::Size(23, 17), cv::Size(35, 40),
                                 cv::Size(64, 48), cv::Size(201, 99)}) {
      for (int threshold : {0, 1, 10, 40, 120, 255}) {
        checkSameAsOpenCv(fast, noise(size.height, size.width, seed++, 0, 255), threshold);
        checkSameAsOpenCv(fast, noise(size.height, size.width, seed++, 0, 12), threshold);     // near black
        checkSameAsOpenCv(fast, noise(size.height, size.width, seed++, 243, 255), threshold);  // near white
        checkSameAsOpenCv(fast, noise(size.height, size.width, seed++, 0, 1) * 255, threshold);  // black and white
      }
      checkSameAsOpenCv(fast, cv::Mat(size, CV_8UC1, cv::Scalar(90)), 1);
    }
  }
  SECTION("plateaus of equal scores (suppression is strict)") {
    cv::Mat blocks(64, 80, CV_8UC1, cv::Scalar(30));
    for (int r = 0; r < blocks.rows; r += 8)
      for (int c = (r / 8) % 2 * 8; c < blocks.cols; c += 16) blocks(cv::Rect(c, r, 8, 8)).setTo(220);
    for (int threshold : {1, 20, 100}) checkSameAsOpenCv(fast, blocks, threshold);
  }
  std::vector<cv::KeyPoint> corners;
  CHECK_THROWS_AS(fast.detect(cv::Mat(20, 20, CV_8UC3), 20, corners), std::invalid_argument);
}
