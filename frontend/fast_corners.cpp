#include "frontend/fast_corners.h"

// OpenCV's universal intrinsics: SSE2 or NEON here, plain C++ where neither exists.
#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <stdexcept>

namespace skidvio {

namespace {

constexpr int kCircle = 16;  ///< pixels on the circle
constexpr int kArc = 9;      ///< contiguous circle pixels that make a corner
/// The circle followed by its first kArc pixels again, so that every arc is
/// one run of the sequence.
constexpr int kWrapped = kCircle + kArc;

/// The circle of radius 3 as (dx, dy), in cv::FAST's order.
constexpr int kCircleXY[kCircle][2] = {{0, 3},  {1, 3},   {2, 2},   {3, 1},   {3, 0},  {3, -1},  {2, -2}, {1, -3},
                                       {0, -3}, {-1, -3}, {-2, -2}, {-3, -1}, {-3, 0}, {-3, 1}, {-2, 2}, {-1, 3}};

/// True when kArc contiguous circle pixels around p are all brighter than
/// `bright` or all darker than `dark`.
bool isCorner(const uchar* p, const int* offset, int dark, int bright) {
  int n_bright = 0, n_dark = 0;
  for (int k = 0; k < kWrapped; ++k) {
    const int x = p[offset[k]];
    n_bright = x > bright ? n_bright + 1 : 0;
    n_dark = x < dark ? n_dark + 1 : 0;
    if (n_bright >= kArc || n_dark >= kArc) return true;
  }
  return false;
}

/// FAST score of a corner: the largest threshold at which it is still one,
/// i.e. the best arc's smallest difference to the centre, minus one (what
/// OpenCV's cornerScore<16> computes).
int cornerScore(const uchar* p, const int* offset) {
  short d[kWrapped];
  for (int k = 0; k < kWrapped; ++k) d[k] = static_cast<short>(p[0] - p[offset[k]]);
  // Eight arcs at once: lane j of `lo` (`hi`) is the smallest (largest)
  // difference over the pixels start + j + 1 .. start + j + 8; with the pixel
  // before or after, that is the arc beginning at start + j or one later.
  cv::v_int16x8 darker = cv::v_setall_s16(-256), brighter = cv::v_setall_s16(256);
  for (int start = 0; start < kCircle; start += 8) {
    cv::v_int16x8 lo = cv::v_load(d + start + 1), hi = lo;
    for (int k = 2; k <= kArc - 1; ++k) {
      const cv::v_int16x8 e = cv::v_load(d + start + k);
      lo = cv::v_min(lo, e);
      hi = cv::v_max(hi, e);
    }
    const cv::v_int16x8 before = cv::v_load(d + start), after = cv::v_load(d + start + kArc);
    darker = cv::v_max(darker, cv::v_max(cv::v_min(lo, before), cv::v_min(lo, after)));
    brighter = cv::v_min(brighter, cv::v_min(cv::v_max(hi, before), cv::v_max(hi, after)));
  }
  return std::max<int>(cv::v_reduce_max(darker), -cv::v_reduce_min(brighter)) - 1;
}

/// The corners of one image row (pixels 3 .. cols - 4): their columns into
/// `column` (increasing), their scores into `score` (indexed by column).
/// Returns how many.
int cornersOfRow(const uchar* row, int cols, const int* offset, int threshold, unsigned char* score, int* column) {
  int n = 0;
  const auto found = [&](int x) {
    column[n++] = x;
    score[x] = static_cast<unsigned char>(cornerScore(row + x, offset));
  };
  const int end = cols - 3;
  int x = 3;
  // Sixteen pixels at a time. First a necessary condition: an arc of nine
  // holds two neighbouring pixels of the four at 0, 4, 8 and 12, so a corner
  // has such a pair both brighter or both darker. Then the exact test, the
  // longest run of brighter (darker) pixels along the wrapped circle. The
  // thresholds saturate: nothing is brighter than 255 or darker than 0, as
  // in the scalar test.
  const cv::v_uint8x16 t = cv::v_setall_u8(static_cast<uchar>(threshold));
  const cv::v_uint8x16 one = cv::v_setall_u8(1), shorter = cv::v_setall_u8(kArc - 1);
  // The pixels x0 + first .. x0 + 15.
  const auto block = [&](int x0, int first) {
    const uchar* p = row + x0;
    const cv::v_uint8x16 v = cv::v_load(p);
    const cv::v_uint8x16 bright = v + t, dark = v - t;
    const cv::v_uint8x16 c0 = cv::v_load(p + offset[0]), c4 = cv::v_load(p + offset[4]);
    const cv::v_uint8x16 c8 = cv::v_load(p + offset[8]), c12 = cv::v_load(p + offset[12]);
    const cv::v_uint8x16 b0 = c0 > bright, b4 = c4 > bright, b8 = c8 > bright, b12 = c12 > bright;
    const cv::v_uint8x16 d0 = c0 < dark, d4 = c4 < dark, d8 = c8 < dark, d12 = c12 < dark;
    const cv::v_uint8x16 candidate = (b0 & b4) | (b4 & b8) | (b8 & b12) | (b12 & b0) | (d0 & d4) | (d4 & d8) |
                                     (d8 & d12) | (d12 & d0);
    if (!cv::v_check_any(candidate)) return;
    cv::v_uint8x16 run_b = cv::v_setzero_u8(), run_d = run_b, longest = run_b;
    for (int k = 0; k < kWrapped; ++k) {
      const cv::v_uint8x16 c = cv::v_load(p + offset[k]);
      run_b = (run_b + one) & (c > bright);
      run_d = (run_d + one) & (c < dark);
      longest = cv::v_max(longest, cv::v_max(run_b, run_d));
    }
    const int mask = cv::v_signmask(longest > shorter) >> first;
    for (int k = 0; (mask >> k) != 0; ++k)
      if ((mask >> k) & 1) found(x0 + first + k);
  };
  for (; x + 16 <= end; x += 16) block(x, 0);
  // The rest as one block ending at the row's end, overlapping the last
  // full one: scalar tests would cost more than the whole row's blocks.
  if (x < end && end - 16 >= 3) {
    block(end - 16, x - (end - 16));
    x = end;
  }
  // Rows too short for a block of sixteen.
  for (; x < end; ++x)
    if (isCorner(row + x, offset, row[x] - threshold, row[x] + threshold)) found(x);
  return n;
}

}  // namespace

void FastCorners::detect(const cv::Mat& grey, int threshold, std::vector<cv::KeyPoint>& corners) {
  if (grey.type() != CV_8UC1) throw std::invalid_argument("FastCorners::detect: image must be CV_8UC1");
  corners.clear();
  threshold = std::clamp(threshold, 0, 255);
  const int rows = grey.rows, cols = grey.cols;
  if (rows < 7 || cols < 7) return;
  int offset[kWrapped];
  const int step = static_cast<int>(grey.step);
  for (int k = 0; k < kWrapped; ++k) offset[k] = kCircleXY[k % kCircle][0] + kCircleXY[k % kCircle][1] * step;

  const std::size_t width = static_cast<std::size_t>(cols);
  if (scores_.size() < 3 * width) {  // grows to the widest image once
    scores_.resize(3 * width);
    columns_.resize(3 * width);
  }
  std::fill(scores_.begin(), scores_.begin() + 3 * cols, 0);
  int count[3] = {0, 0, 0};
  // Row y's corners are found at step y; row y - 1's are kept at step y,
  // when both its neighbour rows have their scores.
  for (int y = 3; y < rows - 2; ++y) {
    const int ring = (y - 3) % 3;
    unsigned char* score = &scores_[static_cast<std::size_t>(ring) * width];
    std::fill(score, score + cols, 0);
    count[ring] = y < rows - 3 ? cornersOfRow(grey.ptr<uchar>(y), cols, offset, threshold, score,
                                              &columns_[static_cast<std::size_t>(ring) * width])
                               : 0;
    if (y == 3) continue;
    const int r_prev = (ring + 2) % 3, r_pprev = (ring + 1) % 3;
    const unsigned char* prev = &scores_[static_cast<std::size_t>(r_prev) * width];
    const unsigned char* pprev = &scores_[static_cast<std::size_t>(r_pprev) * width];
    const int* column = &columns_[static_cast<std::size_t>(r_prev) * width];
    for (int k = 0; k < count[r_prev]; ++k) {
      const int x = column[k];
      const int s = prev[x];
      // Non-maximum suppression: strictly above all eight neighbours.
      if (s > prev[x - 1] && s > prev[x + 1] && s > pprev[x - 1] && s > pprev[x] && s > pprev[x + 1] &&
          s > score[x - 1] && s > score[x] && s > score[x + 1])
        corners.emplace_back(static_cast<float>(x), static_cast<float>(y - 1), 7.0f, -1.0f, static_cast<float>(s));
    }
  }
}

}  // namespace skidvio
