#include "tools/run/keyframe_cost.h"

#include <vector>

#include "core/csv_reader.h"
#include "tools/run/run_outputs.h"
#include "tools/run/run_report.h"

namespace skidvio {

KeyframeCost readKeyframeCost(const std::filesystem::path& timing_csv) {
  CsvReader csv(timing_csv, CsvLayout{kTimingHeader, {kTimingColumns}, FieldSeparator::kComma, true});
  std::vector<double> total_ms;
  while (const CsvRow* row = csv.next()) total_ms.push_back(row->real(kTimingTotalMsColumn, "total [ms]"));
  return {percentile(total_ms, 0.5), percentile(total_ms, 0.99), percentile(total_ms, 1.0)};
}

}  // namespace skidvio
