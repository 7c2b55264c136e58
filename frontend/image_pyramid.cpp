#include "frontend/image_pyramid.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace skidvio {

namespace {

int reflect101(int i, int n) { return cv::borderInterpolate(i, n, cv::BORDER_REFLECT_101); }

}  // namespace

void ImagePyramid::build(const cv::Mat& grey, int max_level, int window_px) {
  if (grey.type() != CV_8UC1) throw std::invalid_argument("ImagePyramid::build: image must be CV_8UC1");
  if (window_px < 3 || max_level < 0)
    throw std::invalid_argument("ImagePyramid::build: window must be at least 3 px, max_level non-negative");
  if (window_px != window_px_) level_.clear();  // other borders: every buffer is shaped again
  window_px_ = window_px;
  if (level_.size() < static_cast<std::size_t>(max_level + 1)) level_.resize(static_cast<std::size_t>(max_level + 1));

  cv::Size size = grey.size();
  levels_ = 0;
  for (int level = 0; level <= max_level; ++level) {
    shapeLevel(level, size);
    Level& here = level_[static_cast<std::size_t>(level)];
    if (level == 0) {
      for (int y = 0; y < size.height; ++y)
        std::memcpy(here.image.ptr(y), grey.ptr(y), static_cast<std::size_t>(size.width));
    } else {
      pyrDown(level_[static_cast<std::size_t>(level - 1)].image, here.image);
    }
    fillImageBorder(here);
    scharr(here);
    levels_ = level + 1;
    size = cv::Size((size.width + 1) / 2, (size.height + 1) / 2);
    if (size.width <= window_px || size.height <= window_px) break;
  }
}

void ImagePyramid::shapeLevel(int level, cv::Size size) {
  Level& here = level_[static_cast<std::size_t>(level)];
  const int b = border();
  if (!here.image.empty() && here.image.size() == size) return;
  const cv::Size bordered(size.width + 2 * b, size.height + 2 * b);
  const cv::Rect inner(b, b, size.width, size.height);
  here.bordered_image.create(bordered, CV_8UC1);
  // The derivatives' borders are zero once and stay so: builds write only
  // the inner views.
  here.bordered_dx = cv::Mat::zeros(bordered, CV_16SC1);
  here.bordered_dy = cv::Mat::zeros(bordered, CV_16SC1);
  here.image = here.bordered_image(inner);
  here.dx = here.bordered_dx(inner);
  here.dy = here.bordered_dy(inner);
  const std::size_t row = static_cast<std::size_t>(std::max(bordered.width, 2 * size.width) + 4);
  if (row_sum_.size() < row) {
    row_sum_.resize(row);
    smooth_.resize(row);
    difference_.resize(row);
  }
}

void ImagePyramid::fillImageBorder(Level& level) const {
  // As cv::copyMakeBorder(BORDER_REFLECT_101): the sides of each inner row
  // first, then whole rows above and below.
  const int b = border(), w = level.image.cols, h = level.image.rows;
  for (int y = 0; y < h; ++y) {
    unsigned char* row = level.image.ptr(y);
    for (int k = 1; k <= b; ++k) {
      row[-k] = row[reflect101(-k, w)];
      row[w - 1 + k] = row[reflect101(w - 1 + k, w)];
    }
  }
  const std::size_t width = static_cast<std::size_t>(w + 2 * b);
  for (int k = 1; k <= b; ++k) {
    std::memcpy(level.bordered_image.ptr(b - k), level.bordered_image.ptr(b + reflect101(-k, h)), width);
    std::memcpy(level.bordered_image.ptr(b + h - 1 + k), level.bordered_image.ptr(b + reflect101(h - 1 + k, h)),
                width);
  }
}

void ImagePyramid::scharr(Level& level) {
  // The 3x3 Scharr kernels [-1 0 1] x [3 10 3] (and transposed), separable:
  // a vertical pass per row into smooth_ (3 10 3) and difference_ (-1 0 1),
  // then the horizontal one. Inside the image the borders are reflected
  // (what cv::buildOpticalFlowPyramid's calcScharrDeriv does).
  const cv::Mat& image = level.image;
  const int w = image.cols, h = image.rows;
  short* smooth = smooth_.data() + 1;  // smooth[-1] and smooth[w] are the reflected columns
  short* difference = difference_.data() + 1;
  for (int y = 0; y < h; ++y) {
    const unsigned char* up = image.ptr(h > 1 ? reflect101(y - 1, h) : 0);
    const unsigned char* mid = image.ptr(y);
    const unsigned char* down = image.ptr(h > 1 ? reflect101(y + 1, h) : 0);
    for (int x = 0; x < w; ++x) {
      smooth[x] = static_cast<short>(3 * (up[x] + down[x]) + 10 * mid[x]);
      difference[x] = static_cast<short>(down[x] - up[x]);
    }
    const int left = w > 1 ? 1 : 0, right = w > 1 ? w - 2 : 0;
    smooth[-1] = smooth[left];
    smooth[w] = smooth[right];
    difference[-1] = difference[left];
    difference[w] = difference[right];
    short* dx = level.dx.ptr<short>(y);
    short* dy = level.dy.ptr<short>(y);
    for (int x = 0; x < w; ++x) {
      dx[x] = static_cast<short>(smooth[x + 1] - smooth[x - 1]);
      dy[x] = static_cast<short>(3 * (difference[x - 1] + difference[x + 1]) + 10 * difference[x]);
    }
  }
}

void ImagePyramid::pyrDown(const cv::Mat& from, cv::Mat& to) {
  // cv::pyrDown on CV_8UC1: the 5-tap kernel [1 4 6 4 1] / 16 along both
  // axes, every second pixel, the source reflected at its edges
  // (BORDER_REFLECT_101), rounded once at the end. All sums are exact
  // integers (at most 256 * 255), so the order of the passes is free.
  const int w = from.cols, h = from.rows;
  unsigned short* sum = row_sum_.data() + 2;  // sum[-2..-1] and sum[w..w+1] are the reflected columns
  for (int y = 0; y < to.rows; ++y) {
    const unsigned char* r0 = from.ptr(reflect101(2 * y - 2, h));
    const unsigned char* r1 = from.ptr(reflect101(2 * y - 1, h));
    const unsigned char* r2 = from.ptr(reflect101(2 * y, h));
    const unsigned char* r3 = from.ptr(reflect101(2 * y + 1, h));
    const unsigned char* r4 = from.ptr(reflect101(2 * y + 2, h));
    for (int x = 0; x < w; ++x)
      sum[x] = static_cast<unsigned short>(r0[x] + r4[x] + 4 * (r1[x] + r3[x]) + 6 * r2[x]);
    for (int k = 1; k <= 2; ++k) {
      sum[-k] = sum[reflect101(-k, w)];
      sum[w - 1 + k] = sum[reflect101(w - 1 + k, w)];
    }
    unsigned char* out = to.ptr(y);
    for (int x = 0; x < to.cols; ++x) {
      const unsigned short* s = sum + 2 * x;
      const int total = s[-2] + s[2] + 4 * (s[-1] + s[1]) + 6 * s[0];
      out[x] = static_cast<unsigned char>((total + 128) >> 8);
    }
  }
}

}  // namespace skidvio
