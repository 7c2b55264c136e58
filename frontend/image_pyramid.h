#pragma once
/// The image pyramid of one frame for PyramidalLucasKanade: each level's
/// image (Gaussian 5-tap pyrDown of the one below, as cv::pyrDown) and its
/// Scharr derivatives (int16, as cv::buildOpticalFlowPyramid makes them),
/// all with a border, so that a KLT window may hang over the image edge
/// without bounds checks. The buffers are kept between builds and resized
/// only when the image size changes (docs/library.md "Memory").
#include <opencv2/core.hpp>

#include <vector>

namespace skidvio {

class ImagePyramid {
 public:
  /// Builds levels 0 (a copy of `grey`, CV_8UC1) to `max_level`, fewer when
  /// a level would be no larger than `window_px` (cv::buildOpticalFlowPyramid's
  /// rule). Borders: reflected (BORDER_REFLECT_101) for the images, zero for
  /// the derivatives, border() pixels wide; a view into a larger image is
  /// reflected at its own edges. Throws std::invalid_argument when
  /// `grey` is not CV_8UC1, `window_px` < 3 or `max_level` < 0.
  void build(const cv::Mat& grey, int max_level, int window_px);

  /// Forgets the image; the buffers stay for the next build.
  void clear() { levels_ = 0; }
  bool empty() const { return levels_ == 0; }
  /// Built levels: 1 + the highest level.
  int levels() const { return levels_; }
  /// The window the pyramid was built for (px).
  int windowPx() const { return window_px_; }
  /// Pixels of border on each side of every level: the window, plus the
  /// vector slack PyramidalLucasKanade reads past the window's right edge.
  int border() const { return window_px_ + kVectorSlackPx; }
  /// Level `level`'s image (CV_8UC1), a view inside its bordered buffer.
  const cv::Mat& image(int level) const { return level_[static_cast<std::size_t>(level)].image; }
  /// Its Scharr derivatives along x and y (CV_16SC1; 32 times the
  /// gradient per pixel), views inside zero-bordered buffers.
  const cv::Mat& dx(int level) const { return level_[static_cast<std::size_t>(level)].dx; }
  const cv::Mat& dy(int level) const { return level_[static_cast<std::size_t>(level)].dy; }

  /// Vector lanes of int16 PyramidalLucasKanade processes a window row in.
  static constexpr int kLanes = 8;
  static constexpr int kVectorSlackPx = kLanes + 1;

 private:
  struct Level {
    cv::Mat bordered_image, bordered_dx, bordered_dy;  // the kept buffers
    cv::Mat image, dx, dy;                             // their inner views
  };
  /// Sizes level `level`'s buffers for an image of `size` (no allocation when
  /// the size is the same as before).
  void shapeLevel(int level, cv::Size size);
  void fillImageBorder(Level& level) const;
  void scharr(Level& level);
  void pyrDown(const cv::Mat& from, cv::Mat& to);

  std::vector<Level> level_;
  int levels_ = 0;
  int window_px_ = 0;
  // Row work buffers of pyrDown and of the Scharr filter.
  std::vector<unsigned short> row_sum_;
  std::vector<short> smooth_, difference_;
};

}  // namespace skidvio
