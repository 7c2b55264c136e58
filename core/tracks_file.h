#pragma once
/// Pre-tracked features `cam0/tracks.csv` (DESIGN.md section 10):
///
///   #timestamp [ns],feature_id,u [px],v [px]
///
/// one row per observation (distorted pixels), the rows of one camera frame
/// consecutive. The reader groups them into one FeatureFrame per timestamp,
/// streaming (it holds the frame being read). A timestamp that reappears
/// after a later one is out of order, and a feature_id repeated within a
/// frame is a duplicate: both are dropped and counted, or thrown, by the
/// TimestampPolicy. A frame stamped far ahead of the frames before and after
/// it is dropped with all its rows (timestamp_jump.h): one absurd stamp costs
/// one frame, not the rest of the file.
#include <cstddef>
#include <filesystem>
#include <string>
#include <unordered_set>

#include "core/csv_reader.h"
#include "core/csv_writer.h"
#include "core/read_stats.h"
#include "core/sensor_data.h"
#include "core/timestamp_check.h"
#include "core/timestamp_jump.h"
#include "core/timestamp_policy.h"

namespace skidvio {

const CsvLayout& tracksCsvLayout();

class TracksReader {
 public:
  /// Opens path and checks its header (InputError if missing or wrong).
  explicit TracksReader(const std::filesystem::path& path, TimestampPolicy policy = TimestampPolicy::kDropAndWarn);

  /// The next frame (timestamps strictly increasing, at least one feature,
  /// feature ids unique), or false at the end of the file. Throws InputError
  /// "file:line: ..." on a malformed row or a file without data rows.
  /// stats().samples counts frames, stats().data_rows observation rows.
  bool next(FeatureFrame& frame);

  const ReadStats& stats() const { return stats_; }
  const std::string& file() const { return csv_.file(); }

 private:
  struct Observation {
    TimeNs t_ns = 0;
    FeatureObservation feature;
  };
  static Observation parse(const CsvRow& row);
  /// Starts the open frame at row (held: its stamp jumped, not yet accepted).
  void open(const Observation& o, const CsvRow& row, bool held);
  /// Adds a row of the open frame's stamp (a repeated feature_id is dropped).
  void addToOpen(const Observation& o, const CsvRow& row);
  /// Hands the open frame out as frame and closes it.
  void deliverOpen(FeatureFrame& frame);
  /// The held frame was a glitch: the row at next_line (0: end of file) came
  /// back to the stream's time. Its rows are dropped and counted (kError: thrown).
  void dropHeld(std::size_t next_line);

  CsvReader csv_;
  TimestampCheck check_;
  TimestampJumpLimit jump_;
  ReadStats stats_;
  /// The frame whose rows are being read; held while its stamp jumped and the
  /// next frame has not shown whether it was a gap or a glitch.
  FeatureFrame open_;
  bool has_open_ = false;
  bool open_held_ = false;
  std::size_t open_line_ = 0;  ///< line of the open frame's first row
  std::size_t open_rows_ = 0;  ///< rows in the open frame
  std::unordered_set<std::int64_t> ids_in_frame_;
};

class TracksWriter {
 public:
  /// Creates (truncates) path and writes the header.
  explicit TracksWriter(const std::filesystem::path& path);

  /// Appends one row per feature. Frame timestamps must be >= 0 and strictly
  /// increasing and feature ids unique within the frame (std::invalid_argument
  /// otherwise). A frame without features writes nothing (the format cannot
  /// hold an empty frame).
  void write(const FeatureFrame& frame);

  void close() { csv_.close(); }
  const std::string& file() const { return csv_.file(); }

 private:
  CsvWriter csv_;
  bool has_last_ = false;
  TimeNs last_t_ns_ = 0;
  std::unordered_set<std::int64_t> ids_in_frame_;
};

}  // namespace skidvio
