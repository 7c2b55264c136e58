#pragma once
/// Strict reading of YAML configuration (STYLE.md "Config", docs/config.md).
///
/// A ConfigReader wraps one map of a yaml-cpp document and knows the file it
/// came from and its key path (`imu`, `camera`, ...). Options structs carry
/// their defaults in-class; a module's read function asks the reader for each
/// of its keys:
///
///     void readImuOptions(ConfigReader& in, ImuOptions& imu) {
///       in.readPositive("rate_hz", imu.rate_hz);   // absent: keeps the default
///       ...
///     }
///
/// Every value is type checked (a string where a number belongs is an error,
/// never a zero), range checked where asked, enums are parsed by name, and
/// finish() reports every key that is present in the file but that no read
/// function asked for, so a typo never silently falls back to a default.
/// All errors are InputError "file:line: key.path: problem".
///
/// The ConfigWriter is the other half: each options struct writes itself
/// back, so the effective configuration of a run can be saved and loaded
/// again to the same values.
#include <yaml-cpp/yaml.h>

#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/pose.h"
#include "core/types.h"

namespace skidvio {

/// The names an enum is written with in a config file. Several names may map
/// to one value (aliases, e.g. Kalibr's `equi`); the first name listed for a
/// value is the one the writer uses.
template <class E>
using EnumNames = std::vector<std::pair<std::string, E>>;

/// One `--set key.path=value` override, as applied to a document.
struct ConfigOverride {
  std::string text;          ///< as given, e.g. "filter.max_clones=15"
  std::string key_path;      ///< "filter.max_clones"
  std::string created_path;  ///< shallowest key path whose node the override created or replaced
};

/// Sets a nested key of `root` from `key.path=value` (command line). The value
/// is parsed as YAML (a scalar, or a flow list such as [1, 2, 3]); missing
/// intermediate sections are created. Does not check the key against any
/// schema: an override of a key no module reads fails later, in the reader's
/// unknown-key check, like a typo in the file. Throws InputError (file
/// `source_name`) when the text has no `=`, an empty key or value, or a path
/// through a key that is not a section.
ConfigOverride applyOverride(YAML::Node& root, const std::string& assignment,
                             const std::string& source_name = "--set");

/// Accepted range of a number, for the range-checked reads.
struct NumberRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_inclusive = true;
  bool hi_inclusive = true;

  static NumberRange positive() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static NumberRange nonNegative() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static NumberRange closed(double lo, double hi) { return {lo, hi, true, true}; }

  bool contains(double x) const;
  /// "a positive number", "a number in [lo, hi]", ...
  std::string describe() const;
};

/// Largest max |R^T R - I| of a rotation block that readRigidTransform
/// accepts (rounded hand-written matrices pass; a wrong matrix does not); the
/// block is then re-orthonormalized.
constexpr double kMaxRotationOrthonormalityError = 1e-3;

class ConfigReader {
 public:
  /// Reader of the root map of a document read from `file` (the name used in
  /// errors). A null root (empty document) reads as an empty map. `overrides`
  /// are those applied to `root` (applyOverride), so that errors in values
  /// they set name the override instead of a line of the file.
  ConfigReader(const YAML::Node& root, std::string file, std::vector<ConfigOverride> overrides = {});

  const std::string& file() const;
  /// Key path of this section, "" at the root.
  const std::string& path() const { return path_; }
  /// Key path of `key` in this section: "imu.rate_hz".
  std::string keyPath(const std::string& key) const;

  /// True when `key` is present (and not null). Counts `key` as valid in
  /// unknown-key messages but does not consume it.
  bool has(const std::string& key);

  /// Reads an optional key into value; when absent, value keeps its
  /// (in-class default) contents and the result is false. Supported T:
  /// double (finite), int, bool, std::string, std::vector<double>,
  /// fixed-size Eigen::Matrix<double, R, C> (C == 1: a list of R numbers;
  /// otherwise a list of R lists of C numbers).
  template <class T>
  bool read(const std::string& key, T& value) {
    return readImpl(key, value, nullptr);
  }
  /// As read, but the key must be present.
  template <class T>
  void require(const std::string& key, T& value) {
    if (!read(key, value)) throw missing(key);
  }

  /// Optional number (or each element of an Eigen vector/matrix) in a range.
  template <class T>
  bool readInRange(const std::string& key, T& value, const NumberRange& range) {
    return readImpl(key, value, &range);
  }
  template <class T>
  bool readInRange(const std::string& key, T& value, double lo, double hi) {
    const NumberRange range = NumberRange::closed(lo, hi);
    return readImpl(key, value, &range);
  }
  template <class T>
  bool readPositive(const std::string& key, T& value) {
    const NumberRange range = NumberRange::positive();
    return readImpl(key, value, &range);
  }
  template <class T>
  bool readNonNegative(const std::string& key, T& value) {
    const NumberRange range = NumberRange::nonNegative();
    return readImpl(key, value, &range);
  }
  template <class T>
  void requireInRange(const std::string& key, T& value, const NumberRange& range) {
    if (!readImpl(key, value, &range)) throw missing(key);
  }
  template <class T>
  void requirePositive(const std::string& key, T& value) {
    requireInRange(key, value, NumberRange::positive());
  }

  /// Optional enum given by name; an unknown name is an error listing the
  /// valid ones.
  template <class E>
  bool readEnum(const std::string& key, E& value, const EnumNames<E>& names) {
    std::vector<std::string> valid;
    for (const auto& entry : names) valid.push_back(entry.first);
    int index = -1;
    if (!readNameImpl(key, valid, index)) return false;
    value = names[static_cast<std::size_t>(index)].second;
    return true;
  }

  template <class E>
  void requireEnum(const std::string& key, E& value, const EnumNames<E>& names) {
    if (!readEnum(key, value, names)) throw missing(key);
  }

  /// A 4x4 homogeneous transform (list of 4 lists of 4 numbers) checked to be
  /// rigid: last row [0, 0, 0, 1], rotation block orthonormal within
  /// kMaxRotationOrthonormalityError (then re-orthonormalized), determinant +1.
  /// The matrix is T_A_B as written; converting conventions is the caller's job.
  bool readRigidTransform(const std::string& key, Pose& T);
  void requireRigidTransform(const std::string& key, Pose& T);

  /// Reader of a nested section. An absent (or empty) section reads as an
  /// empty map, so all its keys keep their defaults; a value that is not a
  /// map is an error.
  ConfigReader child(const std::string& key);

  /// InputError at the line of `key` (or of this section when the key is
  /// absent): "file:line: section.key: problem".
  InputError error(const std::string& key, const std::string& problem) const;
  /// InputError at the line of this section: "file:line: section: problem".
  InputError sectionError(const std::string& problem) const;

  /// Every key under this section (recursively) that is present but was never
  /// read, and every duplicated key; one "file:line: unknown key 'a.b' (valid:
  /// ...)" message each. Empty when the config is clean.
  std::vector<std::string> unknownKeyProblems() const;
  /// Throws InputError (first problem's file and line; what() lists them
  /// all, one a line) when unknownKeyProblems() is not empty. Call it once,
  /// on the root, after every section was read.
  void finish() const;

 private:
  struct Shared;
  struct Entry;

  ConfigReader(std::shared_ptr<Shared> shared, YAML::Node node, std::string path, YAML::Mark mark);

  /// Finds `key` in this section and records it as valid; `consume` marks it read.
  bool lookup(const std::string& key, Entry& entry, bool consume = true);
  InputError missing(const std::string& key) const;
  InputError entryError(const Entry& entry, const std::string& problem) const;
  InputError errorAt(const std::string& path, const YAML::Mark& mark, const std::string& problem) const;

  // Decoders: scalars, then numbers with an optional range.
  bool readImpl(const std::string& key, double& value, const NumberRange* range);
  bool readImpl(const std::string& key, int& value, const NumberRange* range);
  bool readImpl(const std::string& key, bool& value, const NumberRange* range);
  bool readImpl(const std::string& key, std::string& value, const NumberRange* range);
  bool readImpl(const std::string& key, std::vector<double>& value, const NumberRange* range);
  template <int R, int C>
  bool readImpl(const std::string& key, Eigen::Matrix<double, R, C>& value, const NumberRange* range) {
    std::vector<double> row_major;
    if (!readNumbers(key, R, C == 1 ? 0 : C, row_major, range)) return false;
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) value(r, c) = row_major[static_cast<std::size_t>(r * C + c)];
    return true;
  }
  /// rows < 0: a list of any length; cols == 0: a flat list of `rows` numbers;
  /// otherwise a list of `rows` lists of `cols` numbers. Row-major result.
  bool readNumbers(const std::string& key, int rows, int cols, std::vector<double>& row_major,
                   const NumberRange* range);
  bool readNameImpl(const std::string& key, const std::vector<std::string>& valid, int& index);
  void collectUnknown(const YAML::Node& node, const std::string& path, std::vector<std::string>& problems,
                      std::size_t& first_line) const;

  std::shared_ptr<Shared> shared_;
  YAML::Node node_;
  std::string path_;
  YAML::Mark mark_;
};

/// Writes options back as YAML, each value optionally followed by a comment
/// (its unit). Numbers are written with the fewest digits that read back to
/// the same double, so a written config loads to identical values.
class ConfigWriter {
 public:
  ConfigWriter();

  /// A comment line at the current position (before the next key).
  void comment(const std::string& text);

  void write(const std::string& key, double value, const std::string& comment = "");
  void write(const std::string& key, int value, const std::string& comment = "");
  void write(const std::string& key, bool value, const std::string& comment = "");
  void write(const std::string& key, const std::string& value, const std::string& comment = "");
  void write(const std::string& key, const char* value, const std::string& comment = "");
  void write(const std::string& key, const std::vector<double>& value, const std::string& comment = "");
  template <int R, int C>
  void write(const std::string& key, const Eigen::Matrix<double, R, C>& value, const std::string& comment = "") {
    std::vector<double> row_major;
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) row_major.push_back(value(r, c));
    writeNumbers(key, R, C == 1 ? 0 : C, row_major, comment);
  }
  /// A 4x4 homogeneous matrix, as readRigidTransform reads it.
  void writeTransform(const std::string& key, const Pose& T, const std::string& comment = "");

  template <class E>
  void writeEnum(const std::string& key, E value, const EnumNames<E>& names, const std::string& comment = "") {
    for (const auto& entry : names) {
      if (entry.second == value) {
        write(key, entry.first, comment);
        return;
      }
    }
    write(key, "unknown", comment);
  }

  void beginSection(const std::string& key, const std::string& comment = "");
  void endSection();

  /// The document (closes any open sections). Call once, at the end.
  std::string str();

  /// Shortest decimal text that parses back to exactly `value`.
  static std::string formatNumber(double value);

 private:
  void writeNumbers(const std::string& key, int rows, int cols, const std::vector<double>& row_major,
                    const std::string& comment);
  void key(const std::string& key);
  void endValue(const std::string& comment);

  std::unique_ptr<YAML::Emitter> out_;
  int depth_ = 0;
};

}  // namespace skidvio
