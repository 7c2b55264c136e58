#include "frontend/encoded_image_size.h"

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace skidvio {

namespace {

std::uint32_t bigEndian(const unsigned char* p, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

constexpr unsigned char kPngSignature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

/// PNG: the signature, then IHDR: length (4), "IHDR", width (4), height (4).
std::optional<cv::Size> pngSize(const std::vector<unsigned char>& b) {
  if (b.size() < 24 || std::memcmp(b.data(), kPngSignature, sizeof kPngSignature) != 0 ||
      std::memcmp(b.data() + 12, "IHDR", 4) != 0)
    return std::nullopt;
  return cv::Size(static_cast<int>(std::min<std::uint32_t>(bigEndian(&b[16], 4), INT32_MAX)),
                  static_cast<int>(std::min<std::uint32_t>(bigEndian(&b[20], 4), INT32_MAX)));
}

/// JPEG: segments FF xx with a 2-byte length after SOI, up to the first
/// start-of-frame (C0..CF but C4 DHT, C8 JPG, CC DAC): precision (1),
/// height (2), width (2).
std::optional<cv::Size> jpegSize(const std::vector<unsigned char>& b) {
  if (b.size() < 4 || b[0] != 0xFF || b[1] != 0xD8) return std::nullopt;
  std::size_t at = 2;
  while (at + 4 <= b.size() && b[at] == 0xFF) {
    const unsigned char marker = b[at + 1];
    const std::size_t length = bigEndian(&b[at + 2], 2);
    const bool start_of_frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (start_of_frame) {
      if (at + 9 > b.size()) return std::nullopt;
      return cv::Size(static_cast<int>(bigEndian(&b[at + 7], 2)), static_cast<int>(bigEndian(&b[at + 5], 2)));
    }
    at += 2 + length;
  }
  return std::nullopt;
}

}  // namespace

std::optional<cv::Size> encodedImageSize(const std::vector<unsigned char>& encoded) {
  if (const auto png = pngSize(encoded)) return png;
  return jpegSize(encoded);
}

}  // namespace skidvio
