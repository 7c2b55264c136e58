#include "core/config_reader.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

namespace skidvio {

namespace {

std::string joinPath(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

/// True when `path` is `base` or lies below it ("a.b" within "a", "a[2]" within "a").
bool isWithin(const std::string& path, const std::string& base) {
  if (base.empty()) return true;
  if (path.compare(0, base.size(), base) != 0) return false;
  return path.size() == base.size() || path[base.size()] == '.' || path[base.size()] == '[';
}

/// Rotation blocks closer than this to orthonormal are kept as written.
constexpr double kRotationExactTolerance = 1e-12;

std::size_t lineOf(const YAML::Mark& mark) { return mark.is_null() || mark.line < 0 ? 0 : static_cast<std::size_t>(mark.line) + 1; }

/// How a value looks, for "expected X, got Y".
std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size()) + " values";
  if (node.IsMap()) return "a section (a map of keys)";
  if (node.Tag() == "!") return "the quoted string '" + node.Scalar() + "'";
  return "'" + node.Scalar() + "'";
}

bool isQuoted(const YAML::Node& node) { return node.Tag() == "!"; }

bool parseDouble(const std::string& text, double& value) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE) return false;
  value = v;
  return true;
}

bool parseInt(const std::string& text, int& value) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (end != text.c_str() + text.size() || errno == ERANGE) return false;
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) return false;
  value = static_cast<int>(v);
  return true;
}

std::string joinNames(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

/// The closest valid name when it is close enough to be a likely typo.
std::string suggestion(const std::string& name, const std::vector<std::string>& valid) {
  std::string best;
  std::size_t best_distance = name.size() >= 4 ? 2 : 1;
  for (const std::string& v : valid) {
    const std::size_t d = editDistance(name, v);
    if (d <= best_distance && (best.empty() || d < best_distance)) {
      best = v;
      best_distance = d;
    }
  }
  return best;
}

}  // namespace

// ---------------------------------------------------------------------------
// NumberRange

bool NumberRange::contains(double x) const {
  const bool above = lo_inclusive ? x >= lo : x > lo;
  const bool below = hi_inclusive ? x <= hi : x < hi;
  return above && below;
}

std::string NumberRange::describe() const {
  const bool no_lo = std::isinf(lo), no_hi = std::isinf(hi);
  if (!no_lo && no_hi && lo == 0.0) return lo_inclusive ? "a number >= 0" : "a positive number";
  if (no_lo && no_hi) return "a number";
  if (no_hi) return std::string("a number ") + (lo_inclusive ? ">= " : "> ") + ConfigWriter::formatNumber(lo);
  if (no_lo) return std::string("a number ") + (hi_inclusive ? "<= " : "< ") + ConfigWriter::formatNumber(hi);
  return std::string("a number in ") + (lo_inclusive ? "[" : "(") + ConfigWriter::formatNumber(lo) + ", " +
         ConfigWriter::formatNumber(hi) + (hi_inclusive ? "]" : ")");
}

// ---------------------------------------------------------------------------
// Overrides

ConfigOverride applyOverride(YAML::Node& root, const std::string& assignment, const std::string& source_name) {
  const auto fail = [&](const std::string& problem) {
    return InputError(source_name, "override '" + assignment + "': " + problem);
  };
  const auto trim = [](const std::string& s) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  };
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) throw fail("expected key.path=value");
  ConfigOverride result;
  result.text = assignment;
  result.key_path = trim(assignment.substr(0, eq));
  const std::string value_text = trim(assignment.substr(eq + 1));
  if (result.key_path.empty()) throw fail("the key is empty; expected key.path=value");
  if (value_text.empty()) throw fail("the value is empty; expected key.path=value");

  std::vector<std::string> keys;
  std::stringstream parts(result.key_path);
  for (std::string k; std::getline(parts, k, '.');) {
    if (k.empty()) throw fail("empty name in key path '" + result.key_path + "'");
    keys.push_back(k);
  }
  if (result.key_path.back() == '.') throw fail("empty name in key path '" + result.key_path + "'");

  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    throw fail("the value is not valid YAML: " + e.msg);
  }
  if (!value.IsDefined() || value.IsNull()) throw fail("the value is empty (null)");

  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw fail("the config is not a map of sections");

  YAML::Node current;
  current.reset(root);
  std::string path;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    path = joinPath(path, keys[i]);
    const YAML::Node& const_current = current;
    const YAML::Node existing = const_current[keys[i]];
    if (!existing.IsDefined() || existing.IsNull()) {
      current[keys[i]] = YAML::Node(YAML::NodeType::Map);
      if (result.created_path.empty()) result.created_path = path;
    } else if (!existing.IsMap()) {
      throw fail("'" + path + "' is not a section, it holds " + describe(existing));
    }
    YAML::Node next = current[keys[i]];
    current.reset(next);  // rebind; operator= would overwrite the node in the tree
  }
  current[keys.back()] = value;
  if (result.created_path.empty()) result.created_path = result.key_path;
  return result;
}

// ---------------------------------------------------------------------------
// ConfigReader

struct ConfigReader::Shared {
  std::string file;
  std::vector<ConfigOverride> overrides;
  std::map<std::string, std::vector<std::string>> known;  ///< section path -> keys asked for, in order
  std::set<std::string> consumed;                         ///< key paths read as values
  std::set<std::string> sections;                         ///< key paths opened as sections
};

struct ConfigReader::Entry {
  YAML::Node key;
  YAML::Node value;
  std::string path;
};

ConfigReader::ConfigReader(const YAML::Node& root, std::string file, std::vector<ConfigOverride> overrides)
    : shared_(std::make_shared<Shared>()), mark_(YAML::Mark::null_mark()) {
  shared_->file = std::move(file);
  shared_->overrides = std::move(overrides);
  if (!root.IsDefined() || root.IsNull()) {
    node_ = YAML::Node(YAML::NodeType::Map);
  } else if (!root.IsMap()) {
    throw InputError(shared_->file, lineOf(root.Mark()),
                     "expected a map of sections at the top level, got " + describe(root));
  } else {
    node_ = root;
  }
}

ConfigReader::ConfigReader(std::shared_ptr<Shared> shared, YAML::Node node, std::string path, YAML::Mark mark)
    : shared_(std::move(shared)), node_(std::move(node)), path_(std::move(path)), mark_(mark) {}

const std::string& ConfigReader::file() const { return shared_->file; }

std::string ConfigReader::keyPath(const std::string& key) const { return joinPath(path_, key); }

bool ConfigReader::lookup(const std::string& key, Entry& entry, bool consume) {
  std::vector<std::string>& known = shared_->known[path_];
  if (std::find(known.begin(), known.end(), key) == known.end()) known.push_back(key);
  entry.path = keyPath(key);
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      entry.key = it->first;
      entry.value = it->second;
      if (consume) shared_->consumed.insert(entry.path);
      return true;
    }
  }
  return false;
}

bool ConfigReader::has(const std::string& key) {
  Entry entry;
  if (!lookup(key, entry, false)) return false;
  return !entry.value.IsNull();
}

InputError ConfigReader::errorAt(const std::string& path, const YAML::Mark& mark, const std::string& message) const {
  for (const ConfigOverride& o : shared_->overrides) {
    if (isWithin(path, o.created_path)) return InputError(shared_->file, 0, "override '" + o.text + "': " + message);
  }
  return InputError(shared_->file, lineOf(mark), message);
}

InputError ConfigReader::entryError(const Entry& entry, const std::string& problem) const {
  return errorAt(entry.path, entry.key.Mark(), entry.path + ": " + problem);
}

InputError ConfigReader::error(const std::string& key, const std::string& problem) const {
  const std::string path = keyPath(key);
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) return errorAt(path, it->first.Mark(), path + ": " + problem);
  }
  return errorAt(path_, mark_, path + ": " + problem);
}

InputError ConfigReader::sectionError(const std::string& problem) const {
  return errorAt(path_, mark_, (path_.empty() ? std::string() : path_ + ": ") + problem);
}

InputError ConfigReader::missing(const std::string& key) const {
  std::string message = "missing required key '" + keyPath(key) + "'";
  // A present key that nobody reads and that is close to `key` is likely its typo.
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar() || shared_->consumed.count(keyPath(it->first.Scalar()))) continue;
    if (!suggestion(it->first.Scalar(), {key}).empty()) {
      message += " (is '" + keyPath(it->first.Scalar()) + "' on line " + std::to_string(lineOf(it->first.Mark())) +
                 " a typo of it?)";
      break;
    }
  }
  // About the file, even when an override created this section.
  return InputError(shared_->file, lineOf(mark_), message);
}

bool ConfigReader::readImpl(const std::string& key, double& value, const NumberRange* range) {
  std::vector<double> numbers;
  if (!readNumbers(key, 1, -1, numbers, range)) return false;
  value = numbers[0];
  return true;
}

bool ConfigReader::readImpl(const std::string& key, int& value, const NumberRange* range) {
  Entry e;
  if (!lookup(key, e)) return false;
  int parsed = 0;
  if (!e.value.IsScalar() || isQuoted(e.value) || !parseInt(e.value.Scalar(), parsed))
    throw entryError(e, "expected an integer, got " + describe(e.value));
  if (range && !range->contains(parsed))
    throw entryError(e, "expected " + range->describe() + " (an integer), got " + std::to_string(parsed));
  value = parsed;
  return true;
}

bool ConfigReader::readImpl(const std::string& key, bool& value, const NumberRange* /*range*/) {
  Entry e;
  if (!lookup(key, e)) return false;
  bool parsed = false;
  if (!e.value.IsScalar() || isQuoted(e.value) || !YAML::convert<bool>::decode(e.value, parsed))
    throw entryError(e, "expected true or false, got " + describe(e.value));
  value = parsed;
  return true;
}

bool ConfigReader::readImpl(const std::string& key, std::string& value, const NumberRange* /*range*/) {
  Entry e;
  if (!lookup(key, e)) return false;
  if (!e.value.IsScalar()) throw entryError(e, "expected a string, got " + describe(e.value));
  value = e.value.Scalar();
  return true;
}

bool ConfigReader::readImpl(const std::string& key, std::vector<double>& value, const NumberRange* range) {
  return readNumbers(key, -1, 0, value, range);
}

bool ConfigReader::readNumbers(const std::string& key, int rows, int cols, std::vector<double>& row_major,
                               const NumberRange* range) {
  Entry e;
  if (!lookup(key, e)) return false;
  std::vector<double> out;
  const auto number = [&](const YAML::Node& node, const std::string& path, const YAML::Mark& mark) {
    double v = 0.0;
    if (!node.IsScalar() || isQuoted(node) || !parseDouble(node.Scalar(), v))
      throw errorAt(path, mark, path + ": expected a number, got " + describe(node));
    if (!std::isfinite(v)) throw errorAt(path, mark, path + ": expected a finite number, got " + describe(node));
    if (range && !range->contains(v))
      throw errorAt(path, mark, path + ": expected " + range->describe() + ", got " + node.Scalar());
    out.push_back(v);
  };
  const auto elementMark = [&](const YAML::Node& node) {
    return node.Mark().is_null() ? e.key.Mark() : node.Mark();
  };

  if (rows == 1 && cols == -1) {  // a scalar
    number(e.value, e.path, e.key.Mark());
  } else if (cols == 0) {  // a flat list
    if (!e.value.IsSequence()) {
      throw entryError(e, "expected a list of " + (rows < 0 ? std::string() : std::to_string(rows) + " ") +
                              "numbers, got " + describe(e.value));
    }
    if (rows >= 0 && e.value.size() != static_cast<std::size_t>(rows)) {
      throw entryError(e, "expected a list of " + std::to_string(rows) + " numbers, got " +
                              std::to_string(e.value.size()) + " values");
    }
    for (std::size_t i = 0; i < e.value.size(); ++i)
      number(e.value[i], e.path + "[" + std::to_string(i) + "]", elementMark(e.value[i]));
  } else {  // a list of lists
    const std::string shape = "a list of " + std::to_string(rows) + " rows, each a list of " +
                              std::to_string(cols) + " numbers";
    if (!e.value.IsSequence()) throw entryError(e, "expected " + shape + ", got " + describe(e.value));
    if (e.value.size() != static_cast<std::size_t>(rows))
      throw entryError(e, "expected " + shape + ", got " + std::to_string(e.value.size()) + " rows");
    for (std::size_t r = 0; r < e.value.size(); ++r) {
      const YAML::Node row = e.value[r];
      const std::string row_path = e.path + "[" + std::to_string(r) + "]";
      if (!row.IsSequence() || row.size() != static_cast<std::size_t>(cols)) {
        throw errorAt(row_path, elementMark(row), row_path + ": expected a list of " + std::to_string(cols) +
                                                      " numbers, got " + describe(row));
      }
      for (std::size_t c = 0; c < row.size(); ++c)
        number(row[c], row_path + "[" + std::to_string(c) + "]", elementMark(row[c]));
    }
  }
  row_major = std::move(out);
  return true;
}

bool ConfigReader::readNameImpl(const std::string& key, const std::vector<std::string>& valid, int& index) {
  Entry e;
  if (!lookup(key, e)) return false;
  if (!e.value.IsScalar())
    throw entryError(e, "expected one of " + joinNames(valid) + ", got " + describe(e.value));
  const auto it = std::find(valid.begin(), valid.end(), e.value.Scalar());
  if (it == valid.end())
    throw entryError(e, "unknown value '" + e.value.Scalar() + "' (valid: " + joinNames(valid) + ")");
  index = static_cast<int>(it - valid.begin());
  return true;
}

bool ConfigReader::readRigidTransform(const std::string& key, Pose& T) {
  Eigen::Matrix4d M;
  if (!read(key, M)) return false;
  const std::string what = "expected a rigid transform [[R, p], [0, 0, 0, 1]]: ";
  const Eigen::RowVector4d last_row = M.row(3);
  if ((last_row - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    std::ostringstream s;
    s << what << "the last row is [" << last_row << "], not [0 0 0 1]";
    throw error(key, s.str());
  }
  const Mat3 R = M.topLeftCorner<3, 3>();
  const double orthonormality = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (orthonormality > kMaxRotationOrthonormalityError) {
    std::ostringstream s;
    s << what << "the rotation block is not orthonormal (max |R^T R - I| = " << orthonormality << ", allowed "
      << kMaxRotationOrthonormalityError << ")";
    throw error(key, s.str());
  }
  if (R.determinant() < 0.0) throw error(key, what + "the rotation block has determinant -1 (a reflection)");
  if (orthonormality > kRotationExactTolerance) {
    // Nearest rotation (polar decomposition), so rounded input becomes exact.
    const Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    T.R = svd.matrixU() * svd.matrixV().transpose();
  } else {
    T.R = R;
  }
  T.p = M.topRightCorner<3, 1>();
  return true;
}

void ConfigReader::requireRigidTransform(const std::string& key, Pose& T) {
  if (!readRigidTransform(key, T)) throw missing(key);
}

ConfigReader ConfigReader::child(const std::string& key) {
  Entry e;
  const std::string path = keyPath(key);
  shared_->sections.insert(path);
  if (!lookup(key, e, false)) {
    return ConfigReader(shared_, YAML::Node(YAML::NodeType::Map), path, YAML::Mark::null_mark());
  }
  if (e.value.IsNull()) return ConfigReader(shared_, YAML::Node(YAML::NodeType::Map), path, e.key.Mark());
  if (!e.value.IsMap()) throw entryError(e, "expected a section (a map of keys), got " + describe(e.value));
  return ConfigReader(shared_, e.value, path, e.key.Mark());
}

void ConfigReader::collectUnknown(const YAML::Node& node, const std::string& path, std::vector<std::string>& problems,
                                  std::size_t& first_line) const {
  if (!node.IsMap()) return;
  std::map<std::string, std::size_t> seen;  // name -> line
  const auto known_it = shared_->known.find(path);
  const std::vector<std::string> valid = known_it == shared_->known.end() ? std::vector<std::string>{} : known_it->second;
  const auto add = [&](const InputError& error) {
    if (problems.empty()) first_line = error.line();
    problems.push_back(error.what());
  };
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Mark mark = it->first.Mark();
    if (!it->first.IsScalar()) {
      add(errorAt(path, mark, "keys must be plain names, got " + describe(it->first)));
      continue;
    }
    const std::string name = it->first.Scalar();
    const std::string full = joinPath(path, name);
    const auto dup = seen.find(name);
    if (dup != seen.end()) {
      add(errorAt(full, mark,
                  "duplicate key '" + full + "' (first given on line " + std::to_string(dup->second) + ")"));
      continue;
    }
    seen[name] = lineOf(mark);
    if (shared_->sections.count(full)) {
      collectUnknown(it->second, full, problems, first_line);
    } else if (!shared_->consumed.count(full)) {
      std::string message = "unknown key '" + full + "' (valid" + (path.empty() ? "" : " in '" + path + "'") +
                            ": " + joinNames(valid) + ")";
      const std::string guess = suggestion(name, valid);
      if (!guess.empty()) message += "; did you mean '" + joinPath(path, guess) + "'?";
      add(errorAt(full, mark, message));
    }
  }
}

std::vector<std::string> ConfigReader::unknownKeyProblems() const {
  std::vector<std::string> problems;
  std::size_t first_line = 0;
  collectUnknown(node_, path_, problems, first_line);
  return problems;
}

void ConfigReader::finish() const {
  std::vector<std::string> problems;
  std::size_t first_line = 0;
  collectUnknown(node_, path_, problems, first_line);
  if (problems.empty()) return;
  // InputError formats "file:line: problem"; the first problem's prefix is
  // what the constructor adds, the others keep their own.
  std::string first = problems.front();
  const std::string prefix = first_line > 0 ? shared_->file + ":" + std::to_string(first_line) + ": " : shared_->file + ": ";
  if (first.compare(0, prefix.size(), prefix) == 0) first = first.substr(prefix.size());
  std::string text = first;
  for (std::size_t i = 1; i < problems.size(); ++i) text += "\n" + problems[i];
  throw InputError(shared_->file, first_line, text);
}

// ---------------------------------------------------------------------------
// ConfigWriter

namespace {

/// A string the YAML reader would take for something else (a number, a bool,
/// null) or that needs quoting.
bool needsQuotes(const std::string& s) {
  if (s.empty()) return true;
  double d = 0.0;
  if (parseDouble(s, d)) return true;
  static const char* const kReserved[] = {"true", "false", "yes", "no", "on", "off", "null", "y", "n", "~"};
  std::string lower = s;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* r : kReserved)
    if (lower == r) return true;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '/')) return true;
  }
  return !(std::isalpha(static_cast<unsigned char>(s.front())) || s.front() == '_' || s.front() == '/' ||
           s.front() == '.');
}

}  // namespace

ConfigWriter::ConfigWriter() : out_(std::make_unique<YAML::Emitter>()) {
  out_->SetIndent(2);
  *out_ << YAML::BeginMap;
}

std::string ConfigWriter::formatNumber(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  if (value == 0.0) return "0";  // also -0
  char buffer[40];
  if (value == std::floor(value) && std::fabs(value) < 1e15) {
    std::snprintf(buffer, sizeof(buffer), "%.0f", value);
    return buffer;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

void ConfigWriter::comment(const std::string& text) { *out_ << YAML::Comment(text); }

void ConfigWriter::key(const std::string& k) { *out_ << YAML::Key << k << YAML::Value; }

void ConfigWriter::endValue(const std::string& comment) {
  if (!comment.empty()) *out_ << YAML::Comment(comment);
}

void ConfigWriter::write(const std::string& k, double value, const std::string& comment) {
  key(k);
  *out_ << formatNumber(value);
  endValue(comment);
}

void ConfigWriter::write(const std::string& k, int value, const std::string& comment) {
  key(k);
  *out_ << std::to_string(value);
  endValue(comment);
}

void ConfigWriter::write(const std::string& k, bool value, const std::string& comment) {
  key(k);
  *out_ << (value ? "true" : "false");
  endValue(comment);
}

void ConfigWriter::write(const std::string& k, const std::string& value, const std::string& comment) {
  key(k);
  if (needsQuotes(value)) *out_ << YAML::DoubleQuoted;
  *out_ << value;
  endValue(comment);
}

void ConfigWriter::write(const std::string& k, const char* value, const std::string& comment) {
  write(k, std::string(value), comment);
}

void ConfigWriter::write(const std::string& k, const std::vector<double>& value, const std::string& comment) {
  writeNumbers(k, static_cast<int>(value.size()), 0, value, comment);
}

void ConfigWriter::writeNumbers(const std::string& k, int rows, int cols, const std::vector<double>& row_major,
                                const std::string& comment) {
  key(k);
  if (cols == 0) {
    *out_ << YAML::Flow << YAML::BeginSeq;
    for (double v : row_major) *out_ << formatNumber(v);
    *out_ << YAML::EndSeq;
    endValue(comment);
    return;
  }
  if (!comment.empty()) *out_ << YAML::Comment(comment);
  *out_ << YAML::BeginSeq;
  for (int r = 0; r < rows; ++r) {
    *out_ << YAML::Flow << YAML::BeginSeq;
    for (int c = 0; c < cols; ++c) *out_ << formatNumber(row_major[static_cast<std::size_t>(r * cols + c)]);
    *out_ << YAML::EndSeq;
  }
  *out_ << YAML::EndSeq;
}

void ConfigWriter::writeTransform(const std::string& k, const Pose& T, const std::string& comment) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = T.R;
  M.topRightCorner<3, 1>() = T.p;
  write(k, M, comment);
}

void ConfigWriter::beginSection(const std::string& k, const std::string& comment) {
  *out_ << YAML::Key << k;
  if (!comment.empty()) *out_ << YAML::Comment(comment);
  *out_ << YAML::Value << YAML::BeginMap;
  ++depth_;
}

void ConfigWriter::endSection() {
  if (depth_ == 0) return;
  *out_ << YAML::EndMap;
  --depth_;
}

std::string ConfigWriter::str() {
  while (depth_ > 0) endSection();
  *out_ << YAML::EndMap;
  if (!out_->good()) throw std::logic_error("ConfigWriter: invalid YAML emitted: " + out_->GetLastError());
  return std::string(out_->c_str()) + "\n";
}

}  // namespace skidvio
