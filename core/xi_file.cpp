#include "core/xi_file.h"

namespace skidvio {
namespace {
constexpr std::size_t kXiColumns = 1 + XiIndex::kDim;
constexpr std::size_t kXiSigmaColumns = kXiColumns + XiIndex::kDim;
constexpr const char* kXiNames[XiIndex::kDim] = {"X_v", "Y_l", "Y_r", "alpha_l", "alpha_r"};
constexpr const char* kSigmaNames[XiIndex::kDim] = {"sigma_X_v", "sigma_Y_l", "sigma_Y_r", "sigma_alpha_l",
                                                    "sigma_alpha_r"};
}  // namespace

const CsvLayout& XiCsvFormat::layout() {
  static const CsvLayout kLayout{"#timestamp [ns],X_v [m],Y_l [m],Y_r [m],alpha_l,alpha_r",
                                 {kXiColumns, kXiSigmaColumns}};
  return kLayout;
}

const std::string& XiCsvFormat::headerWithSigma() {
  static const std::string kHeader =
      layout().header + ",sigma_X_v [m],sigma_Y_l [m],sigma_Y_r [m],sigma_alpha_l,sigma_alpha_r";
  return kHeader;
}

StampedXi XiCsvFormat::parse(const CsvRow& row) {
  StampedXi s;
  s.t_ns = row.timestampNs(0);
  for (int k = 0; k < XiIndex::kDim; ++k) s.xi(k) = row.real(1 + static_cast<std::size_t>(k), kXiNames[k]);
  if (row.size() == kXiSigmaColumns) {
    Vec5 sigma;
    for (int k = 0; k < XiIndex::kDim; ++k) {
      sigma(k) = row.real(kXiColumns + static_cast<std::size_t>(k), kSigmaNames[k]);
      if (sigma(k) < 0.0) {
        row.fail(std::string("expected a non-negative ") + kSigmaNames[k] + ", got " + std::to_string(sigma(k)));
      }
    }
    s.sigma = sigma;
  }
  return s;
}

void XiCsvFormat::format(const StampedXi& s, CsvWriter& out) {
  out.addInt(s.t_ns);
  for (int k = 0; k < XiIndex::kDim; ++k) out.addReal(s.xi(k));
  if (s.sigma) {
    for (int k = 0; k < XiIndex::kDim; ++k) out.addReal((*s.sigma)(k));
  }
}

}  // namespace skidvio
