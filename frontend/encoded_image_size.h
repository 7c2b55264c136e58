#pragma once
/// The size an encoded image states in its header, read before decoding
/// (docs/frontend.md): OpenCV allocates the whole image from the header
/// first, so a damaged PNG of 100 bytes stating 30000 x 30000 px takes
/// 2.7 GB before its data turns out to be missing (found by the fuzz target
/// png_image, test/fuzz/README.md).
#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace skidvio {

/// Largest image the loader decodes: 64 Mpx (an 8K sensor has 33 Mpx).
constexpr double kMaxImagePixels = 64.0 * 1024 * 1024;

/// Width and height from a PNG's IHDR or a JPEG's first SOF segment; empty
/// for other formats or when the header is cut short.
std::optional<cv::Size> encodedImageSize(const std::vector<unsigned char>& encoded);

}  // namespace skidvio
