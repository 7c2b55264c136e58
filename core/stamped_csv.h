#pragma once
/// A reader and a writer for any file of one timestamped sample per row,
/// parameterised by a Format that knows the columns (sensor_files.h,
/// xi_file.h, tum_file.h). A Format provides
///
///   using Sample = ...;                                   // has TimeNs t_ns
///   static const CsvLayout& layout();
///   static Sample parse(const CsvRow& row);               // strict, throws InputError
///   static void format(const Sample& s, CsvWriter& out);  // the fields of one row
///
/// The reader streams: it holds one line, never the file.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/csv_reader.h"
#include "core/csv_writer.h"
#include "core/read_stats.h"
#include "core/error.h"
#include "core/timestamp_check.h"
#include "core/timestamp_jump.h"
#include "core/timestamp_policy.h"

namespace skidvio {

template <typename Format>
class StampedCsvReader {
 public:
  using Sample = typename Format::Sample;

  /// Opens path and checks its header (InputError if missing or wrong).
  explicit StampedCsvReader(const std::filesystem::path& path, TimestampPolicy policy = TimestampPolicy::kDropAndWarn)
      : csv_(path, Format::layout()), check_(policy) {}

  /// The next sample in strictly increasing time, or false at the end of the
  /// file. Rows with a duplicated or out-of-order timestamp are dropped and
  /// counted in stats() (kDropAndWarn) or throw (kError); so is a row stamped
  /// far ahead of both the row before and the row after it (timestamp_jump.h),
  /// which is held until the next row shows whether it was a gap. Any
  /// malformed row, and a file without data rows, throws InputError
  /// "file:line: ...".
  bool next(Sample& sample) {
    if (ready_) return deliver(sample);
    while (const CsvRow* row = csv_.next()) {
      ++stats_.data_rows;
      Sample parsed = Format::parse(*row);
      if (held_ && parsed.t_ns > check_.lastNs()) {
        if (parsed.t_ns > held_->sample.t_ns) {
          // A real gap: the held row is kept, this one follows it, unless it
          // jumps ahead again (an absurd stamp right after the gap).
          check_.acceptConfirmed(held_->sample.t_ns, held_->line);
          ready_ = std::move(held_->sample);
          held_.reset();
          if (jump_.isJump(check_.lastNs(), parsed.t_ns))
            held_ = Held{std::move(parsed), row->line()};
          else if (check_.accept(parsed.t_ns, *row, stats_))
            pending_after_ready_ = std::move(parsed);
          return deliver(sample);
        }
        dropHeld(row->line());
      }
      if (!held_ && check_.hasLast() && parsed.t_ns > check_.lastNs() && jump_.isJump(check_.lastNs(), parsed.t_ns)) {
        held_ = Held{std::move(parsed), row->line()};
        continue;
      }
      if (!check_.accept(parsed.t_ns, *row, stats_)) continue;
      ready_ = std::move(parsed);
      return deliver(sample);
    }
    if (held_) {
      // The last row jumped and no row tells what it was.
      if (TimestampJumpLimit::keepsFinalJump(check_.lastNs(), held_->sample.t_ns, stats_.spanNs())) {
        check_.acceptConfirmed(held_->sample.t_ns, held_->line);
        ready_ = std::move(held_->sample);
        held_.reset();
        return deliver(sample);
      }
      dropHeld(0);
    }
    return false;
  }

  /// All remaining samples (for small files: ground truth, gps, image lists).
  std::vector<Sample> readAll() {
    std::vector<Sample> samples;
    Sample s;
    while (next(s)) samples.push_back(s);
    return samples;
  }

  const ReadStats& stats() const { return stats_; }
  const std::string& file() const { return csv_.file(); }

 private:
  struct Held {
    Sample sample;
    std::size_t line = 0;
  };

  bool deliver(Sample& sample) {
    stats_.noteSample(ready_->t_ns);
    jump_.add(ready_->t_ns);
    sample = std::move(*ready_);
    ready_ = std::move(pending_after_ready_);
    pending_after_ready_.reset();
    return true;
  }

  /// The held row was a glitch: the row at next_line (0: end of file) came
  /// back to the stream's time.
  void dropHeld(std::size_t next_line) {
    const std::string problem = TimestampJumpLimit::glitchProblem("row", held_->sample.t_ns, check_.lastLine(),
                                                                  check_.lastNs(), next_line);
    const InputError error(csv_.file(), held_->line, problem + "; row dropped");
    held_.reset();
    if (check_.policy() == TimestampPolicy::kError) throw InputError(error.file(), error.line(), problem);
    ++stats_.jumps;
    stats_.warn(error.what());
  }

  CsvReader csv_;
  TimestampCheck check_;
  TimestampJumpLimit jump_;
  ReadStats stats_;
  std::optional<Held> held_;
  std::optional<Sample> ready_, pending_after_ready_;
};

template <typename Format>
class StampedCsvWriter {
 public:
  using Sample = typename Format::Sample;

  /// Creates (truncates) path and writes the header (by default the format's).
  explicit StampedCsvWriter(const std::filesystem::path& path, const std::string& header = Format::layout().header)
      : csv_(path, header, Format::layout().separator) {}

  /// Appends one row. Timestamps must be >= 0 and strictly increasing, as the
  /// readers require (std::invalid_argument otherwise).
  void write(const Sample& sample) {
    if (sample.t_ns < 0 || (rows_ > 0 && sample.t_ns <= last_t_ns_)) {
      throw std::invalid_argument(csv_.file() + ": timestamps must be non-negative and strictly increasing, got " +
                                  std::to_string(sample.t_ns) + " after " + std::to_string(last_t_ns_));
    }
    try {
      Format::format(sample, csv_);
      csv_.endRow();
    } catch (...) {
      csv_.discardRow();  // no partial row left behind
      throw;
    }
    last_t_ns_ = sample.t_ns;
    ++rows_;
  }

  /// Flushes and closes; throws std::runtime_error on a write failure.
  void close() { csv_.close(); }
  const std::string& file() const { return csv_.file(); }
  std::size_t rows() const { return rows_; }

 private:
  CsvWriter csv_;
  TimeNs last_t_ns_ = 0;
  std::size_t rows_ = 0;
};

}  // namespace skidvio
