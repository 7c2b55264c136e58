#pragma once
/// Kinematic parameters xi over time (DESIGN.md section 3): the simulator's
/// truth `truth/xi.csv` and the estimator's per-keyframe `xi.csv`.
///
///   #timestamp [ns],X_v [m],Y_l [m],Y_r [m],alpha_l,alpha_r
///   [,sigma_X_v [m],sigma_Y_l [m],sigma_Y_r [m],sigma_alpha_l,sigma_alpha_r]
///
/// The sigma columns (1-sigma standard deviations) are optional: a file has
/// them on every row or on none, as its header says.
#include <filesystem>
#include <optional>
#include <string>

#include "core/csv_reader.h"
#include "core/csv_writer.h"
#include "core/icr_model.h"
#include "core/stamped_csv.h"

namespace skidvio {

struct StampedXi {
  TimeNs t_ns = 0;
  Xi xi = Xi::Zero();         ///< [X_v, Y_l, Y_r (m), alpha_l, alpha_r]
  std::optional<Vec5> sigma;  ///< 1-sigma of each entry, same units; >= 0
};

/// Reads 6 or 11 columns; values finite, sigmas >= 0. xi is not checked for
/// physical sense (an estimate file may record a diverged filter).
struct XiCsvFormat {
  using Sample = StampedXi;
  static const CsvLayout& layout();  ///< header without sigma columns
  static const std::string& headerWithSigma();
  static StampedXi parse(const CsvRow& row);
  static void format(const StampedXi& s, CsvWriter& out);
};

using XiReader = StampedCsvReader<XiCsvFormat>;

/// Writes a stamped-xi file, with or without the sigma columns; every sample
/// must then have (or not have) sigma (std::invalid_argument otherwise).
class XiWriter {
 public:
  explicit XiWriter(const std::filesystem::path& path, bool with_sigma = false)
      : csv_(path, with_sigma ? XiCsvFormat::headerWithSigma() : XiCsvFormat::layout().header) {}

  void write(const StampedXi& sample) { csv_.write(sample); }
  void close() { csv_.close(); }
  const std::string& file() const { return csv_.file(); }

 private:
  StampedCsvWriter<XiCsvFormat> csv_;
};

}  // namespace skidvio
