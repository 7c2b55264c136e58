#pragma once
// Shared inputs of the config tests: a minimal valid config with known line
// numbers, and line edits on it.
#include <sstream>
#include <string>
#include <vector>

namespace skidvio::test {

/// Only the required keys (plus imu.rate_hz on line 2). Line numbers:
///  1 imu:            5 camera:                 10 T_cam_imu:     15 T_I_O:
///  2 rate_hz         6 distortion_model        11-14 its rows    16-19 its rows
///  3 kinematics:     7 intrinsics
///  4 track_width     8 distortion_coeffs, 9 resolution
inline const std::string& minimalConfig() {
  static const std::string text =
      "imu:\n"
      "  rate_hz: 200\n"
      "kinematics:\n"
      "  track_width: 0.4\n"
      "camera:\n"
      "  distortion_model: radtan\n"
      "  intrinsics: [400, 410, 320, 240]\n"
      "  distortion_coeffs: [0, 0, 0, 0]\n"
      "  resolution: [640, 480]\n"
      "  T_cam_imu:\n"
      "    - [0, -1, 0, 0]\n"
      "    - [0, 0, -1, 0.1]\n"
      "    - [1, 0, 0, -0.2]\n"
      "    - [0, 0, 0, 1]\n"
      "T_I_O:\n"
      "  - [1, 0, 0, 0]\n"
      "  - [0, 1, 0, 0]\n"
      "  - [0, 0, 1, -0.2]\n"
      "  - [0, 0, 0, 1]\n";
  return text;
}

inline std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

inline std::string joinLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

/// `text` with its 1-based line `line` replaced by `replacement` (may hold several lines).
inline std::string replaceLine(const std::string& text, std::size_t line, const std::string& replacement) {
  std::vector<std::string> lines = splitLines(text);
  lines.at(line - 1) = replacement;
  return joinLines(lines);
}

/// `text` with `inserted` placed after its 1-based line `after` (0: at the top).
inline std::string insertAfter(const std::string& text, std::size_t after, const std::string& inserted) {
  std::vector<std::string> lines = splitLines(text);
  lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(after), inserted);
  return joinLines(lines);
}

}  // namespace skidvio::test
