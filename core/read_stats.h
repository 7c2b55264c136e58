#pragma once
/// What a reader did with a file: rows, time span, and every sample it
/// dropped under TimestampPolicy::kDropAndWarn, so dropping is never silent
/// (docs/dataset_format.md). Tools report it; the library never prints.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/types.h"

namespace skidvio {

struct ReadStats {
  /// Warnings kept in `warnings`; later ones are only counted.
  static constexpr std::size_t kMaxWarnings = 10;

  std::size_t data_rows = 0;          ///< data rows parsed (observations for tracks.csv)
  std::size_t samples = 0;            ///< samples delivered (frames for tracks.csv)
  std::size_t duplicated = 0;         ///< rows dropped: timestamp equal to the previous sample's
  std::size_t out_of_order = 0;       ///< rows dropped: timestamp before the previous sample's
  std::size_t duplicate_ids = 0;      ///< tracks.csv rows dropped: feature_id repeated within one frame
  std::size_t jumps = 0;              ///< rows dropped: stamped far ahead of the samples before and after it
                                      ///< (timestamp_jump.h; tracks.csv: every row of such a frame)
  TimeNs first_t_ns = 0;              ///< first delivered sample (valid when samples > 0)
  TimeNs last_t_ns = 0;               ///< last delivered sample
  std::size_t warning_count = 0;      ///< all warnings, kept or not
  std::vector<std::string> warnings;  ///< the first kMaxWarnings, each "file:line: ..."

  std::size_t dropped() const { return duplicated + out_of_order + duplicate_ids + jumps; }

  /// Time from the first to the last delivered sample, ns.
  TimeNs spanNs() const { return samples > 0 ? last_t_ns - first_t_ns : 0; }

  /// Samples per second over the span (0 with fewer than two samples).
  double meanRateHz() const { return samples > 1 && spanNs() > 0 ? (samples - 1) / toSeconds(spanNs()) : 0.0; }

  void noteSample(TimeNs t_ns) {
    if (samples == 0) first_t_ns = t_ns;
    last_t_ns = t_ns;
    ++samples;
  }

  void warn(std::string message) {
    ++warning_count;
    if (warnings.size() < kMaxWarnings) warnings.push_back(std::move(message));
  }
};

}  // namespace skidvio
