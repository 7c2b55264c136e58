#include "core/timestamp_check.h"

#include <string>

#include "core/error.h"

namespace skidvio {

bool TimestampCheck::accept(TimeNs t_ns, const CsvRow& row, ReadStats& stats) {
  if (!has_last_ || t_ns > last_t_ns_) {
    has_last_ = true;
    last_t_ns_ = t_ns;
    last_line_ = row.line();
    return true;
  }
  const bool duplicated = t_ns == last_t_ns_;
  const std::string problem = "expected a timestamp after " + std::to_string(last_t_ns_) + " ns (line " +
                              std::to_string(last_line_) + "), got " + std::to_string(t_ns) + " ns (" +
                              (duplicated ? "duplicated" : "out of order") + ")";
  if (policy_ == TimestampPolicy::kError) row.fail(problem);
  (duplicated ? stats.duplicated : stats.out_of_order) += 1;
  stats.warn(InputError(row.file(), row.line(), problem + "; row dropped").what());
  return false;
}

}  // namespace skidvio
