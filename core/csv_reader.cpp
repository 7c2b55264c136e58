#include "core/csv_reader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>
#include <utility>

#include "core/error.h"

namespace skidvio {
namespace {

constexpr std::size_t kMaxQuotedChars = 48;
constexpr std::int64_t kNsPerSecondInt = 1000000000;
constexpr int kNsDecimals = 9;

bool isBlank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && isBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && isBlank(s.back())) s.remove_suffix(1);
  return s;
}

/// 'text' for a message, shortened when long.
std::string quote(std::string_view s) {
  if (s.empty()) return "an empty field";
  if (s.size() > kMaxQuotedChars) return "'" + std::string(s.substr(0, kMaxQuotedChars)) + "...'";
  return "'" + std::string(s) + "'";
}

std::string lowercase(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool allDigits(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

}  // namespace

// ---------------------------------------------------------------- CsvRow

void CsvRow::fail(const std::string& problem) const {
  std::string message = problem;
  if (unterminated_) message += " (the last line has no end of line: is the file truncated?)";
  throw InputError(*file_, line_, message);
}

std::int64_t CsvRow::integer(std::size_t i, const char* column) const {
  const std::string_view s = fields_[i];
  std::int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec == std::errc::result_out_of_range) {
    fail(std::string("expected an integer within int64 range for ") + column + ", got " + quote(s));
  }
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) {
    fail(std::string("expected an integer for ") + column + ", got " + quote(s));
  }
  return value;
}

double CsvRow::real(std::size_t i, const char* column) const {
  std::string_view s = fields_[i];
  std::string_view digits = s;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);  // from_chars takes no '+'
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range) {
    fail(std::string("expected a number within double range for ") + column + ", got " + quote(s));
  }
  if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size()) {
    fail(std::string("expected a number for ") + column + ", got " + quote(s));
  }
  if (!std::isfinite(value)) fail(std::string("expected a finite number for ") + column + ", got " + quote(s));
  return value;
}

TimeNs CsvRow::timestampNs(std::size_t i) const {
  const TimeNs t_ns = integer(i, "timestamp [ns]");
  if (t_ns < 0) fail("expected a non-negative timestamp [ns], got " + quote(fields_[i]));
  return t_ns;
}

TimeNs CsvRow::timestampSeconds(std::size_t i) const {
  const std::string_view s = fields_[i];
  const std::size_t dot = s.find('.');
  const std::string_view whole = s.substr(0, dot);
  const std::string_view frac = dot == std::string_view::npos ? std::string_view() : s.substr(dot + 1);
  const bool plain_decimal = !(whole.empty() && frac.empty()) && allDigits(whole) && allDigits(frac);
  if (!plain_decimal) {
    // Exponent form or garbage: parse as a double (ns-exact only near zero).
    const double t_s = real(i, "timestamp [s]");
    if (t_s < 0.0) fail("expected a non-negative timestamp [s], got " + quote(s));
    if (t_s >= static_cast<double>(std::numeric_limits<TimeNs>::max()) / kNsPerSecond) {
      fail("expected a timestamp [s] within int64 nanoseconds, got " + quote(s));
    }
    return fromSeconds(t_s);
  }
  constexpr std::int64_t kMaxSeconds = std::numeric_limits<TimeNs>::max() / kNsPerSecondInt - 1;
  std::int64_t seconds = 0;
  if (!whole.empty()) {
    const auto [ptr, ec] = std::from_chars(whole.data(), whole.data() + whole.size(), seconds);
    if (ec != std::errc() || ptr != whole.data() + whole.size() || seconds > kMaxSeconds) {
      fail("expected a timestamp [s] within int64 nanoseconds, got " + quote(s));
    }
  }
  std::int64_t ns = 0;
  for (int k = 0; k < kNsDecimals; ++k) {
    ns = ns * 10 + (k < static_cast<int>(frac.size()) ? frac[static_cast<std::size_t>(k)] - '0' : 0);
  }
  if (frac.size() > static_cast<std::size_t>(kNsDecimals) && frac[kNsDecimals] >= '5') ++ns;  // round half up
  return seconds * kNsPerSecondInt + ns;
}

std::string CsvRow::text(std::size_t i, const char* column) const {
  if (fields_[i].empty()) fail(std::string("expected a non-empty ") + column + ", got an empty field");
  return std::string(fields_[i]);
}

// ------------------------------------------------------------- CsvReader

CsvReader::CsvReader(const std::filesystem::path& path, CsvLayout layout)
    : file_(std::make_shared<const std::string>(path.string())),
      layout_(std::move(layout)),
      in_(path, std::ios::binary) {
  if (!in_) {
    throw InputError(*file_, "expected a readable file, got an error opening it (missing or no permission?)");
  }
  columns_ = layout_.column_counts.empty() ? 0 : layout_.column_counts.front();
  row_.file_ = file_;
  if (layout_.has_header) readHeader();
}

bool CsvReader::readLine() {
  if (!std::getline(in_, line_)) {
    if (in_.bad()) throw InputError(*file_, line_number_ + 1, "expected a readable line, got a read error");
    return false;
  }
  ++line_number_;
  line_unterminated_ = in_.eof();
  if (!line_.empty() && line_.back() == '\r') line_.pop_back();                          // CRLF
  if (line_number_ == 1 && line_.compare(0, 3, "\xEF\xBB\xBF") == 0) line_.erase(0, 3);  // UTF-8 BOM
  return true;
}

void CsvReader::split(std::string_view text, std::vector<std::string_view>& fields) const {
  fields.clear();
  if (layout_.separator == FieldSeparator::kComma) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = text.find(',', start);
      fields.push_back(
          trim(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    return;
  }
  std::size_t k = 0;
  while (k < text.size()) {
    while (k < text.size() && isBlank(text[k])) ++k;
    const std::size_t start = k;
    while (k < text.size() && !isBlank(text[k])) ++k;
    if (k > start) fields.push_back(text.substr(start, k - start));
  }
}

void CsvReader::readHeader() {
  while (readLine()) {
    const std::string_view text = trim(line_);
    if (text.empty()) continue;
    if (text.front() != '#') {
      throw InputError(*file_, line_number_,
                       "expected a header line like '" + layout_.header + "', got " + quote(text));
    }
    std::vector<std::string_view> names;
    split(text.substr(1), names);
    const bool count_ok = std::find(layout_.column_counts.begin(), layout_.column_counts.end(), names.size()) !=
                          layout_.column_counts.end();
    if (!count_ok) {
      std::string counts;
      for (std::size_t n : layout_.column_counts) counts += (counts.empty() ? "" : " or ") + std::to_string(n);
      throw InputError(*file_, line_number_,
                       "expected a header with " + counts + " columns like '" + layout_.header + "', got " +
                           std::to_string(names.size()) + " columns " + quote(text));
    }
    if (lowercase(names.front()).find("timestamp") == std::string::npos) {
      throw InputError(*file_, line_number_,
                       "expected the header's first column to be the timestamp, like '" + layout_.header + "', got " +
                           quote(names.front()));
    }
    columns_ = names.size();
    return;
  }
  throw InputError(*file_, std::max<std::size_t>(line_number_, 1),
                   "expected a header line like '" + layout_.header + "', got an empty file");
}

const CsvRow* CsvReader::next() {
  while (readLine()) {
    const std::string_view text = trim(line_);
    if (text.empty() || text.front() == '#') continue;
    split(text, row_.fields_);
    row_.line_ = line_number_;
    row_.unterminated_ = line_unterminated_;
    if (row_.fields_.size() != columns_) {
      row_.fail("expected " + std::to_string(columns_) + " fields" + (layout_.has_header ? " (as the header)" : "") +
                ", got " + std::to_string(row_.fields_.size()));
    }
    ++data_rows_;
    return &row_;
  }
  if (data_rows_ == 0) {
    throw InputError(*file_, std::max<std::size_t>(line_number_, 1),
                     "expected at least one data row, got none (the file has no data)");
  }
  return nullptr;
}

}  // namespace skidvio
