#pragma once
/// The estimator's wall time per keyframe over a run (KeyframeTiming::
/// total_ms): what the report, `compare` and the filter-vs-BA tables quote.
/// Read back from the run's timing.csv once it is closed, so the run keeps
/// nothing per keyframe; the file holds the exact doubles (csv_writer.h).
#include <filesystem>

namespace skidvio {

struct KeyframeCost {
  double median_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;  ///< nearest rank, as percentile()
};

/// From the timing.csv of a run with at least one keyframe (run_outputs.h);
/// InputError naming file and line otherwise.
KeyframeCost readKeyframeCost(const std::filesystem::path& timing_csv);

}  // namespace skidvio
