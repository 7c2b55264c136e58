#pragma once
/// Errors for bad input. Tools catch them and turn them into a message and a
/// non-zero exit code; the library never exits the process.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace skidvio {

/// Unusable input data or configuration. what() reads "file:line: problem"
/// (or "file: problem" when no line applies), ready to print.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, std::size_t line, const std::string& problem)
      : std::runtime_error(format(file, line, problem)), file_(file), line_(line), problem_(problem) {}
  InputError(const std::string& file, const std::string& problem) : InputError(file, 0, problem) {}

  const std::string& file() const { return file_; }
  /// 1-based line number, 0 when the problem is not tied to a line.
  std::size_t line() const { return line_; }
  const std::string& problem() const { return problem_; }

 private:
  static std::string format(const std::string& file, std::size_t line, const std::string& problem) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    return s + ": " + problem;
  }
  std::string file_;
  std::size_t line_;
  std::string problem_;
};

}  // namespace skidvio
