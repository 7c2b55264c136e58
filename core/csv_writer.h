#pragma once
/// The generic writer under every dataset and trajectory file: a header line,
/// then rows built field by field. Numbers are written so that the readers
/// (csv_reader.h) get back exactly what was written: integers in full,
/// doubles in their shortest round-trip form (std::to_chars), timestamps in
/// seconds with 9 decimals.
///
/// Programmer errors (a non-finite value, a wrong field count, a separator
/// inside a text field) throw std::invalid_argument; I/O failures throw
/// std::runtime_error naming the file.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "core/csv_reader.h"
#include "core/types.h"

namespace skidvio {

class CsvWriter {
 public:
  /// Creates (truncates) path and writes header, a line starting with '#';
  /// its column count fixes the number of fields of every row.
  CsvWriter(const std::filesystem::path& path, const std::string& header,
            FieldSeparator separator = FieldSeparator::kComma);
  CsvWriter(CsvWriter&&) = default;
  CsvWriter& operator=(CsvWriter&&) = default;

  CsvWriter& addInt(std::int64_t value);
  /// Shortest decimal that reads back to exactly value; value must be finite.
  CsvWriter& addReal(double value);
  /// Nanoseconds as decimal seconds "s.nnnnnnnnn" (TUM); t_ns >= 0.
  CsvWriter& addSeconds(TimeNs t_ns);
  /// Text without separators, '#' at the start, or line breaks; non-empty.
  CsvWriter& addText(std::string_view text);
  /// Ends the row; throws if it does not have the header's number of fields.
  void endRow();
  /// Forgets the fields added since the last endRow (after a failed add).
  void discardRow();

  /// Flushes and closes; throws std::runtime_error if anything failed to be
  /// written. Destroying an unclosed writer also flushes, but cannot report.
  void close();

  const std::string& file() const { return file_; }
  std::size_t columns() const { return columns_; }

 private:
  void beginField();

  std::string file_;
  FieldSeparator separator_;
  std::ofstream out_;
  std::string row_;
  std::size_t fields_in_row_ = 0;
  std::size_t columns_ = 0;
};

}  // namespace skidvio
