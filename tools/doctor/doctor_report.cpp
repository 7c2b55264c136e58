#include "tools/doctor/doctor_report.h"

#include <algorithm>
#include <sstream>

namespace skidvio {

const char* verdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kOk:
      return "ok";
    case Verdict::kWarn:
      return "warn";
    case Verdict::kFail:
      return "fail";
  }
  return "unknown";
}

Verdict DoctorReport::worst() const {
  Verdict worst = Verdict::kOk;
  for (const Finding& f : findings) worst = std::max(worst, f.verdict);
  return worst;
}

std::size_t DoctorReport::count(Verdict verdict) const {
  return static_cast<std::size_t>(
      std::count_if(findings.begin(), findings.end(), [&](const Finding& f) { return f.verdict == verdict; }));
}

std::string doctorReportText(const DoctorReport& report) {
  std::ostringstream out;
  out << "skidvio doctor: dataset " << report.dataset << ", config " << report.config << "\n";
  for (const Finding& f : report.findings) {
    const std::string tag = std::string("[") + verdictName(f.verdict) + "]";
    out << "  " << tag << std::string(7 - tag.size(), ' ') << f.title << ": " << f.reason << "\n";
    for (const std::string& line : f.details) out << "           " << line << "\n";
  }
  out << "\nsuggested config patch:\n";
  std::istringstream patch(report.patch_yaml);
  for (std::string line; std::getline(patch, line);) out << "  " << line << "\n";
  out << "\nverdict: " << verdictName(report.worst()) << " (" << report.count(Verdict::kFail) << " fail, "
      << report.count(Verdict::kWarn) << " warn, " << report.count(Verdict::kOk) << " ok)\n";
  return out.str();
}

std::string doctorReportJson(const DoctorReport& report) {
  nlohmann::json findings = nlohmann::json::array();
  for (const Finding& f : report.findings) {
    findings.push_back({{"id", f.id},
                        {"title", f.title},
                        {"verdict", verdictName(f.verdict)},
                        {"reason", f.reason},
                        {"details", f.details},
                        {"values", f.values}});
  }
  const nlohmann::json root = {{"dataset", report.dataset},
                               {"config", report.config},
                               {"verdict", verdictName(report.worst())},
                               {"counts",
                                {{"ok", report.count(Verdict::kOk)},
                                 {"warn", report.count(Verdict::kWarn)},
                                 {"fail", report.count(Verdict::kFail)}}},
                               {"findings", findings},
                               {"config_patch", report.patch_yaml}};
  return root.dump(2) + "\n";
}

}  // namespace skidvio
