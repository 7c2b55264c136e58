#include "frontend/pyramidal_lucas_kanade.h"

// OpenCV's universal intrinsics: SSE2 or NEON here, plain C++ where neither exists.
#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <stdexcept>

namespace skidvio {

namespace {

constexpr int kLanes = ImagePyramid::kLanes;
static_assert(kLanes == cv::v_int16x8::nlanes, "a patch row chunk is one v_int16x8");

constexpr int kWeightBits = 14;  ///< bilinear weights sum to 1 << kWeightBits
constexpr int kIntensityFractionBits = 5;  ///< patch intensities are 32 times the grey level
/// The patch's sums (of products of two 14-bit-scaled values, by the two
/// extra shifts, 2^20 in all) back to intensity units, as OpenCV scales them.
constexpr float kSumScale = 1.0f / (1 << 20);
/// Smallest eigenvalue of the normal matrix per window pixel below which a
/// patch is textureless (cv::calcOpticalFlowPyrLK's default minEigThreshold).
constexpr float kMinEigenvalue = 1e-4f;
/// An update that undoes the previous one within this (px) is an oscillation:
/// the level stops halfway between (as OpenCV does).
constexpr float kOscillationPx = 0.01f;
/// Rows summed in int32 before the sums go to float: 16 rows of two products
/// of at most 8160 * 4080 each stay below 2^31.
constexpr int kRowsPerIntegerSum = 16;

/// Bilinear weights of the pixels (x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1)
/// for the fraction (a, b), in pairs as v_dotprod takes them: `top` holds
/// w00, w01 repeated, `bottom` w10, w11.
struct BilinearWeights {
  cv::v_int16x8 top, bottom;
};

BilinearWeights bilinearWeights(float a, float b) {
  // Rounded as OpenCV rounds them, the fourth taking the remainder so that
  // the four sum exactly to 1 << kWeightBits.
  const int w00 = cvRound((1.f - a) * (1.f - b) * (1 << kWeightBits));
  const int w01 = cvRound(a * (1.f - b) * (1 << kWeightBits));
  const int w10 = cvRound((1.f - a) * b * (1 << kWeightBits));
  const int w11 = (1 << kWeightBits) - w00 - w01 - w10;
  const short s00 = static_cast<short>(w00), s01 = static_cast<short>(w01);
  const short s10 = static_cast<short>(w10), s11 = static_cast<short>(w11);
  return {cv::v_int16x8(s00, s01, s00, s01, s00, s01, s00, s01), cv::v_int16x8(s10, s11, s10, s11, s10, s11, s10, s11)};
}

/// A row of eight pixels and their right neighbours, interleaved in pairs
/// (p0, p1, p1, p2, ...) as v_dotprod with BilinearWeights takes them.
struct PixelPairs {
  cv::v_int16x8 low, high;  // pixels 0..3 and 4..7
};

PixelPairs pairsOf(const cv::v_int16x8& pixels, const cv::v_int16x8& right) {
  PixelPairs p;
  cv::v_zip(pixels, right, p.low, p.high);
  return p;
}

PixelPairs greyPairs(const unsigned char* p) {
  return pairsOf(cv::v_reinterpret_as_s16(cv::v_load_expand(p)), cv::v_reinterpret_as_s16(cv::v_load_expand(p + 1)));
}

PixelPairs derivativePairs(const short* p) { return pairsOf(cv::v_load(p), cv::v_load(p + 1)); }

/// Bilinear interpolation of eight pixels from the pairs of two rows,
/// rounded and shifted right by `shift`.
template <int shift>
cv::v_int16x8 interpolate(const PixelPairs& top, const PixelPairs& bottom, const BilinearWeights& w) {
  const cv::v_int32x4 round = cv::v_setall_s32(1 << (shift - 1));
  const cv::v_int32x4 low = cv::v_dotprod(top.low, w.top, round) + cv::v_dotprod(bottom.low, w.bottom);
  const cv::v_int32x4 high = cv::v_dotprod(top.high, w.top, round) + cv::v_dotprod(bottom.high, w.bottom);
  return cv::v_pack(low >> shift, high >> shift);
}

/// Grey levels come out with kIntensityFractionBits fractional bits,
/// derivatives at their own scale.
constexpr int kGreyShift = kWeightBits - kIntensityFractionBits;
constexpr int kDerivativeShift = kWeightBits;

bool windowOutside(cv::Point i, int window_px, const cv::Mat& image) {
  return i.x < -window_px || i.x >= image.cols || i.y < -window_px || i.y >= image.rows;
}

cv::Point floorOf(cv::Point2f p) { return cv::Point(cvFloor(p.x), cvFloor(p.y)); }

}  // namespace

PyramidalLucasKanade::PyramidalLucasKanade(int window_px, int max_iterations, double epsilon_px)
    : window_px_(window_px),
      max_iterations_(max_iterations),
      epsilon2_px2_(epsilon_px * epsilon_px),
      chunks_((window_px + kLanes - 1) / kLanes) {
  if (window_px < 3 || window_px % 2 == 0 || max_iterations < 1 || !(epsilon_px > 0.0))
    throw std::invalid_argument("PyramidalLucasKanade: window must be odd and >= 3, iterations >= 1, epsilon > 0");
  const std::size_t patch = static_cast<std::size_t>(chunks_ * window_px_ * kLanes);
  patch_.resize(patch);
  patch_dx_.resize(patch);
  patch_dy_.resize(patch);
  last_lanes_.resize(kLanes);
  for (int k = 0; k < kLanes; ++k)
    last_lanes_[static_cast<std::size_t>(k)] = (chunks_ - 1) * kLanes + k < window_px ? -1 : 0;
}

void PyramidalLucasKanade::track(const ImagePyramid& from, const ImagePyramid& to,
                                 const std::vector<cv::Point2f>& from_uv, std::vector<cv::Point2f>& to_uv,
                                 int max_level, bool start_at_to_uv, std::vector<unsigned char>& found) {
  const std::size_t n = from_uv.size();
  if (from.empty() || to.empty()) throw std::invalid_argument("PyramidalLucasKanade::track: empty pyramid");
  if (from.windowPx() != window_px_ || to.windowPx() != window_px_)
    throw std::invalid_argument("PyramidalLucasKanade::track: pyramids built for another window");
  if (from.image(0).size() != to.image(0).size())
    throw std::invalid_argument("PyramidalLucasKanade::track: images differ in size");
  if (start_at_to_uv && to_uv.size() != n)
    throw std::invalid_argument("PyramidalLucasKanade::track: to_uv must have one start per point");
  to_uv.resize(n);
  found.assign(n, 1);
  max_level = std::clamp(max_level, 0, std::min(from.levels(), to.levels()) - 1);
  const float half = (window_px_ - 1) * 0.5f;
  for (std::size_t i = 0; i < n; ++i) {
    cv::Point2f to_pt;
    for (int level = max_level; level >= 0; --level) {
      const float scale = static_cast<float>(1.0 / (1 << level));
      const cv::Point2f from_pt = from_uv[i] * scale;
      if (level == max_level)
        to_pt = start_at_to_uv ? to_uv[i] * scale : from_pt;
      else
        to_pt *= 2.f;
      // A coarse level that fails leaves the point where it was; only the
      // full image decides.
      if (!trackLevel(from, to, level, from_pt, to_pt) && level == 0) found[i] = 0;
    }
    // OpenCV, asked for errors, also fails a point whose final window is
    // outside the image.
    if (found[i] && windowOutside(floorOf(to_pt - cv::Point2f(half, half)), window_px_, to.image(0))) found[i] = 0;
    to_uv[i] = to_pt;
  }
}

bool PyramidalLucasKanade::trackLevel(const ImagePyramid& from, const ImagePyramid& to, int level,
                                      cv::Point2f from_pt, cv::Point2f& to_pt) {
  const cv::Point2f half((window_px_ - 1) * 0.5f, (window_px_ - 1) * 0.5f);
  const cv::Point2f from_origin = from_pt - half;
  if (windowOutside(floorOf(from_origin), window_px_, from.image(level))) return false;
  const cv::Vec3f A = samplePatch(from, level, from_origin);
  const float A11 = A[0], A12 = A[1], A22 = A[2];
  const float det = A11 * A22 - A12 * A12;
  const float min_eigenvalue =
      (A22 + A11 - std::sqrt((A11 - A22) * (A11 - A22) + 4.f * A12 * A12)) / (2 * window_px_ * window_px_);
  if (min_eigenvalue < kMinEigenvalue || det < FLT_EPSILON) return false;
  const float inv_det = 1.f / det;

  const cv::Mat& J = to.image(level);
  cv::Point2f origin = to_pt - half;
  cv::Point2f previous_delta;
  for (int iteration = 0; iteration < max_iterations_; ++iteration) {
    if (windowOutside(floorOf(origin), window_px_, J)) return false;
    const cv::Vec2f b = mismatch(J, origin);
    // Gauss-Newton step: A delta = -b.
    const cv::Point2f delta((A12 * b[1] - A22 * b[0]) * inv_det, (A12 * b[0] - A11 * b[1]) * inv_det);
    origin += delta;
    to_pt = origin + half;
    if (delta.ddot(delta) <= epsilon2_px2_) break;
    if (iteration > 0 && std::abs(delta.x + previous_delta.x) < kOscillationPx &&
        std::abs(delta.y + previous_delta.y) < kOscillationPx) {
      to_pt -= delta * 0.5f;
      break;
    }
    previous_delta = delta;
  }
  return true;
}

cv::Vec3f PyramidalLucasKanade::samplePatch(const ImagePyramid& from, int level, cv::Point2f origin) {
  const cv::Point corner = floorOf(origin);
  const BilinearWeights w = bilinearWeights(origin.x - corner.x, origin.y - corner.y);
  const cv::Mat &I = from.image(level), &Ix = from.dx(level), &Iy = from.dy(level);
  // Negative offsets reach into the pyramid's borders.
  const std::ptrdiff_t step = static_cast<std::ptrdiff_t>(I.step);
  const std::ptrdiff_t dstep = static_cast<std::ptrdiff_t>(Ix.step1());
  const std::ptrdiff_t origin_offset = corner.y * step + corner.x;
  const std::ptrdiff_t dorigin_offset = corner.y * dstep + corner.x;
  const cv::v_int16x8 last_lanes = cv::v_load(last_lanes_.data()), all = cv::v_setall_s16(-1);
  cv::v_float32x4 a11 = cv::v_setzero_f32(), a12 = a11, a22 = a11;
  for (int c = 0; c < chunks_; ++c) {
    const cv::v_int16x8 inside = c == chunks_ - 1 ? last_lanes : all;
    const unsigned char* grey = I.data + origin_offset + c * kLanes;
    const short* dx = Ix.ptr<short>() + dorigin_offset + c * kLanes;
    const short* dy = Iy.ptr<short>() + dorigin_offset + c * kLanes;
    PixelPairs grey_top = greyPairs(grey), dx_top = derivativePairs(dx), dy_top = derivativePairs(dy);
    short* out = &patch_[static_cast<std::size_t>(c * window_px_ * kLanes)];
    short* out_dx = &patch_dx_[static_cast<std::size_t>(c * window_px_ * kLanes)];
    short* out_dy = &patch_dy_[static_cast<std::size_t>(c * window_px_ * kLanes)];
    for (int y0 = 0; y0 < window_px_; y0 += kRowsPerIntegerSum) {
      cv::v_int32x4 s11 = cv::v_setzero_s32(), s12 = s11, s22 = s11;
      for (int y = y0; y < std::min(y0 + kRowsPerIntegerSum, window_px_); ++y) {
        const PixelPairs grey_bottom = greyPairs(grey + (y + 1) * step);
        const PixelPairs dx_bottom = derivativePairs(dx + (y + 1) * dstep);
        const PixelPairs dy_bottom = derivativePairs(dy + (y + 1) * dstep);
        const cv::v_int16x8 gx = interpolate<kDerivativeShift>(dx_top, dx_bottom, w) & inside;
        const cv::v_int16x8 gy = interpolate<kDerivativeShift>(dy_top, dy_bottom, w) & inside;
        cv::v_store(out + y * kLanes, interpolate<kGreyShift>(grey_top, grey_bottom, w) & inside);
        cv::v_store(out_dx + y * kLanes, gx);
        cv::v_store(out_dy + y * kLanes, gy);
        s11 += cv::v_dotprod(gx, gx);
        s12 += cv::v_dotprod(gx, gy);
        s22 += cv::v_dotprod(gy, gy);
        grey_top = grey_bottom;
        dx_top = dx_bottom;
        dy_top = dy_bottom;
      }
      a11 += cv::v_cvt_f32(s11);
      a12 += cv::v_cvt_f32(s12);
      a22 += cv::v_cvt_f32(s22);
    }
  }
  return cv::Vec3f(cv::v_reduce_sum(a11) * kSumScale, cv::v_reduce_sum(a12) * kSumScale,
                   cv::v_reduce_sum(a22) * kSumScale);
}

cv::Vec2f PyramidalLucasKanade::mismatch(const cv::Mat& to, cv::Point2f origin) const {
  const cv::Point corner = floorOf(origin);
  const BilinearWeights w = bilinearWeights(origin.x - corner.x, origin.y - corner.y);
  const std::ptrdiff_t step = static_cast<std::ptrdiff_t>(to.step);
  const unsigned char* base = to.data + corner.y * step + corner.x;
  cv::v_float32x4 b1 = cv::v_setzero_f32(), b2 = b1;
  for (int c = 0; c < chunks_; ++c) {
    const unsigned char* grey = base + c * kLanes;
    const short* patch = &patch_[static_cast<std::size_t>(c * window_px_ * kLanes)];
    const short* patch_dx = &patch_dx_[static_cast<std::size_t>(c * window_px_ * kLanes)];
    const short* patch_dy = &patch_dy_[static_cast<std::size_t>(c * window_px_ * kLanes)];
    PixelPairs top = greyPairs(grey);
    for (int y0 = 0; y0 < window_px_; y0 += kRowsPerIntegerSum) {
      cv::v_int32x4 s1 = cv::v_setzero_s32(), s2 = s1;
      for (int y = y0; y < std::min(y0 + kRowsPerIntegerSum, window_px_); ++y) {
        const PixelPairs bottom = greyPairs(grey + (y + 1) * step);
        // Lanes past the window have zero gradients: they add nothing.
        const cv::v_int16x8 diff = interpolate<kGreyShift>(top, bottom, w) - cv::v_load(patch + y * kLanes);
        s1 += cv::v_dotprod(diff, cv::v_load(patch_dx + y * kLanes));
        s2 += cv::v_dotprod(diff, cv::v_load(patch_dy + y * kLanes));
        top = bottom;
      }
      b1 += cv::v_cvt_f32(s1);
      b2 += cv::v_cvt_f32(s2);
    }
  }
  return cv::Vec2f(cv::v_reduce_sum(b1) * kSumScale, cv::v_reduce_sum(b2) * kSumScale);
}

}  // namespace skidvio
