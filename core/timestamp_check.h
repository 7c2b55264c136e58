#pragma once
/// The one place that enforces strictly increasing timestamps under a
/// TimestampPolicy (docs/dataset_format.md).
#include <cstddef>

#include "core/csv_reader.h"
#include "core/read_stats.h"
#include "core/timestamp_policy.h"
#include "core/types.h"

namespace skidvio {

class TimestampCheck {
 public:
  explicit TimestampCheck(TimestampPolicy policy) : policy_(policy) {}

  /// True when t_ns is after the last accepted timestamp (it becomes the last).
  /// Otherwise the row is duplicated (equal) or out of order (earlier):
  /// kError throws InputError naming row's file and line; kDropAndWarn counts
  /// it in stats, adds a warning and returns false (the caller drops the row).
  bool accept(TimeNs t_ns, const CsvRow& row, ReadStats& stats);

  TimestampPolicy policy() const { return policy_; }
  bool hasLast() const { return has_last_; }
  TimeNs lastNs() const { return last_t_ns_; }
  std::size_t lastLine() const { return last_line_; }
  /// Accepts a sample known to be after the last one (a held row confirmed
  /// by the row after it, timestamp_jump.h).
  void acceptConfirmed(TimeNs t_ns, std::size_t line) {
    has_last_ = true;
    last_t_ns_ = t_ns;
    last_line_ = line;
  }

 private:
  TimestampPolicy policy_;
  bool has_last_ = false;
  TimeNs last_t_ns_ = 0;
  std::size_t last_line_ = 0;
};

}  // namespace skidvio
