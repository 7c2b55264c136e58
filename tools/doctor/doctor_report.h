#pragma once
/// The doctor's findings (docs/doctor.md): each a verdict (ok / warn / fail)
/// with a one-line reason, optional detail lines and its numbers, printed for
/// people and written as JSON for machines. Strings only; the tool writes them.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace skidvio {

enum class Verdict { kOk, kWarn, kFail };

/// "ok", "warn", "fail".
const char* verdictName(Verdict verdict);

struct Finding {
  std::string id;      ///< stable machine name, e.g. "rate.imu0", "gravity.direction"
  std::string title;   ///< for people, e.g. "imu0 rate"
  Verdict verdict = Verdict::kOk;
  std::string reason;  ///< one line
  std::vector<std::string> details;  ///< further lines, printed indented
  nlohmann::json values = nlohmann::json::object();  ///< the numbers behind it, SI units in the names
};

struct DoctorReport {
  std::string dataset;
  std::string config;
  std::vector<Finding> findings;
  std::string patch_yaml;  ///< the suggested config patch (config_patch.h)

  /// The worst verdict (kOk when there are no findings).
  Verdict worst() const;
  std::size_t count(Verdict verdict) const;
};

/// The report for the terminal: one line per finding ("[warn] title: reason"),
/// its details indented, the patch, and a closing count of the verdicts.
std::string doctorReportText(const DoctorReport& report);

/// Pretty-printed JSON: dataset, config, verdict, counts, findings (id, title,
/// verdict, reason, details, values) and the patch text.
std::string doctorReportJson(const DoctorReport& report);

}  // namespace skidvio
