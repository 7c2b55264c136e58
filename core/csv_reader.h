#pragma once
/// The generic, strict reader under every dataset and trajectory file
/// (DESIGN.md section 10, docs/dataset_format.md): it streams one line at a
/// time with its 1-based line number, skips blank and `#` comment lines,
/// accepts CRLF, checks the header's column count and parses fields strictly.
/// Every problem throws InputError "file:line: expected ..., got ...".
///
/// The per-format readers (stamped_csv.h, tracks_file.h) sit on top of it.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.h"

namespace skidvio {

/// How the fields of a line are separated.
enum class FieldSeparator {
  kComma,       ///< ASL/EuRoC CSV: one ',' between fields, spaces around a field ignored
  kWhitespace,  ///< TUM: any run of spaces and tabs
};

/// What the lines of one file type must look like.
struct CsvLayout {
  /// Canonical header line, e.g. "#timestamp [ns],v_left [m s^-1],v_right [m s^-1]".
  /// Writers write it; readers quote it in messages.
  std::string header;
  /// Accepted numbers of columns. With a header, the header picks one and
  /// every row must have that many; without, the first entry is used.
  std::vector<std::size_t> column_counts;
  FieldSeparator separator = FieldSeparator::kComma;
  /// true: the first `#` line is the header; its column count must be one of
  /// column_counts and its first column must mention "timestamp" (names and
  /// units may differ, as EuRoC's "#timestamp [ns],w_RS_S_x [rad s^-1],...").
  /// false (TUM): `#` lines are all comments.
  bool has_header = true;
};

/// One data line split into trimmed fields, with the typed accessors that
/// turn a bad field into InputError naming file, line and column. Its views
/// point into the reader's line buffer: valid until the reader's next call.
class CsvRow {
 public:
  std::size_t size() const { return fields_.size(); }
  std::string_view field(std::size_t i) const { return fields_[i]; }
  /// 1-based line number in the file.
  std::size_t line() const { return line_; }
  const std::string& file() const { return *file_; }

  /// Field i as int64 (std::from_chars, whole field, overflow rejected).
  std::int64_t integer(std::size_t i, const char* column) const;
  /// Field i as a finite double (whole field consumed; NaN, inf and
  /// out-of-range values rejected).
  double real(std::size_t i, const char* column) const;
  /// Field i as a timestamp in integer nanoseconds, >= 0.
  TimeNs timestampNs(std::size_t i) const;
  /// Field i as a timestamp in decimal seconds ("1403636579.763555584"),
  /// converted to ns exactly (digits beyond the 9th decimal are rounded), >= 0.
  TimeNs timestampSeconds(std::size_t i) const;
  /// Field i as non-empty text.
  std::string text(std::size_t i, const char* column) const;

  /// Throws InputError(file, line, problem); when this is a last line without
  /// an end of line, adds that the file looks truncated.
  [[noreturn]] void fail(const std::string& problem) const;

 private:
  friend class CsvReader;
  std::shared_ptr<const std::string> file_;  ///< shared with the reader, so both can move
  std::size_t line_ = 0;
  bool unterminated_ = false;  ///< the line had no '\n': last line of the file
  std::vector<std::string_view> fields_;
};

/// Streams the data rows of one file. Holds one line in memory, never the file.
class CsvReader {
 public:
  /// Opens path and reads up to and including the header (if the layout has
  /// one). Throws InputError if the file cannot be opened, is empty, or its
  /// header is wrong.
  CsvReader(const std::filesystem::path& path, CsvLayout layout);

  /// The next data row, or nullptr at the end of the file. Throws InputError
  /// on a wrong number of fields, and at the end of a file that had no data
  /// row at all. The pointer is valid until the next call.
  const CsvRow* next();

  /// The file's path as given, used in every message.
  const std::string& file() const { return *file_; }
  /// Number of columns every row must have (fixed by the header).
  std::size_t columns() const { return columns_; }
  const CsvLayout& layout() const { return layout_; }

 private:
  /// Reads the next line into line_; false at end of file.
  bool readLine();
  void split(std::string_view text, std::vector<std::string_view>& fields) const;
  void readHeader();

  std::shared_ptr<const std::string> file_;
  CsvLayout layout_;
  std::ifstream in_;
  std::string line_;
  std::size_t line_number_ = 0;
  bool line_unterminated_ = false;
  std::size_t columns_ = 0;
  std::size_t data_rows_ = 0;
  CsvRow row_;
};

}  // namespace skidvio
