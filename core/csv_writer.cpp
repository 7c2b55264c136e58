#include "core/csv_writer.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace skidvio {
namespace {

std::size_t countHeaderColumns(const std::string& header, FieldSeparator separator) {
  std::size_t n = 0;
  if (separator == FieldSeparator::kComma)
    return 1 + static_cast<std::size_t>(std::count(header.begin(), header.end(), ','));
  bool in_token = false;
  for (std::size_t k = 1; k < header.size(); ++k) {  // skip '#'
    const bool blank = header[k] == ' ' || header[k] == '\t';
    if (!blank && !in_token) ++n;
    in_token = !blank;
  }
  return n;
}

}  // namespace

CsvWriter::CsvWriter(const std::filesystem::path& path, const std::string& header, FieldSeparator separator)
    : file_(path.string()), separator_(separator), out_(path, std::ios::binary | std::ios::trunc) {
  if (header.empty() || header.front() != '#') throw std::invalid_argument(file_ + ": a header must start with '#'");
  if (!out_) throw std::runtime_error(file_ + ": cannot open for writing");
  columns_ = countHeaderColumns(header, separator);
  out_ << header << '\n';
}

void CsvWriter::beginField() {
  if (fields_in_row_ > 0) row_ += separator_ == FieldSeparator::kComma ? ',' : ' ';
  ++fields_in_row_;
}

CsvWriter& CsvWriter::addInt(std::int64_t value) {
  beginField();
  std::array<char, 24> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  row_.append(buf.data(), result.ptr);
  return *this;
}

CsvWriter& CsvWriter::addReal(double value) {
  if (!std::isfinite(value)) throw std::invalid_argument(file_ + ": refusing to write a non-finite value");
  beginField();
  std::array<char, 32> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  row_.append(buf.data(), result.ptr);
  return *this;
}

CsvWriter& CsvWriter::addSeconds(TimeNs t_ns) {
  if (t_ns < 0) throw std::invalid_argument(file_ + ": refusing to write a negative timestamp");
  beginField();
  std::array<char, 32> buf{};
  const int n = std::snprintf(buf.data(), buf.size(), "%lld.%09lld", static_cast<long long>(t_ns / 1000000000),
                              static_cast<long long>(t_ns % 1000000000));
  row_.append(buf.data(), static_cast<std::size_t>(n));
  return *this;
}

CsvWriter& CsvWriter::addText(std::string_view text) {
  const bool bad = text.empty() || text.front() == '#' || text.find_first_of("\r\n") != std::string_view::npos ||
                   text.find(separator_ == FieldSeparator::kComma ? "," : " ") != std::string_view::npos ||
                   (separator_ == FieldSeparator::kWhitespace && text.find('\t') != std::string_view::npos);
  if (bad)
    throw std::invalid_argument(file_ + ": text field '" + std::string(text) + "' cannot be written as one field");
  beginField();
  row_.append(text);
  return *this;
}

void CsvWriter::discardRow() {
  row_.clear();
  fields_in_row_ = 0;
}

void CsvWriter::endRow() {
  if (fields_in_row_ != columns_) {
    const std::size_t got = fields_in_row_;
    discardRow();
    throw std::invalid_argument(file_ + ": a row needs " + std::to_string(columns_) + " fields, got " +
                                std::to_string(got));
  }
  row_ += '\n';
  out_ << row_;
  row_.clear();
  fields_in_row_ = 0;
}

void CsvWriter::close() {
  if (!out_.is_open()) return;
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) throw std::runtime_error(file_ + ": writing failed (disk full?)");
}

}  // namespace skidvio
