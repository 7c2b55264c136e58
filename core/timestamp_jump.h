#pragma once
/// One absurd timestamp must cost one sample, not the rest of the file: a
/// stamp far ahead of the stream (a clock glitch, INT64_MAX, a row from
/// another recording) would otherwise be accepted and make every later row
/// "out of order". A forward jump larger than the limit is held until the
/// next row shows what it was: a real gap (the next row is after it: both are
/// kept) or a glitch (the next row falls between the last sample and it: the
/// jumped row is dropped and counted). Used by StampedCsvReader and, with a
/// frame of rows as the sample, TracksReader.
#include <algorithm>
#include <cstddef>
#include <string>

#include "core/sample_spacing.h"
#include "core/types.h"

namespace skidvio {

/// The jump limit: kSpacings median spacings of the stream, at least kFloorS.
class TimestampJumpLimit {
 public:
  static constexpr double kSpacings = 50.0;
  static constexpr double kFloorS = 1.0;
  /// A jump of the last row, which no later row can confirm, is taken for a
  /// glitch only when longer than the data before it and than this (s).
  static constexpr double kMaxFinalJumpS = 3600.0;

  /// Whether a held sample at the end of the data, which no later row can
  /// confirm, is kept: unless its jump is longer than both the data before it
  /// (span_ns) and kMaxFinalJumpS.
  static bool keepsFinalJump(TimeNs last_ns, TimeNs held_ns, TimeNs span_ns) {
    const double jump_s = (static_cast<double>(held_ns) - static_cast<double>(last_ns)) * 1e-9;
    return jump_s <= std::max(toSeconds(span_ns), kMaxFinalJumpS);
  }

  /// What is wrong with a held sample found to be a glitch, for its warning
  /// or error: `sample` names it ("row", "frame"), next_line is the row that
  /// came back to the stream's time (0: the end of the file).
  static std::string glitchProblem(const std::string& sample, TimeNs held_ns, std::size_t last_line, TimeNs last_ns,
                                   std::size_t next_line) {
    return "timestamp " + std::to_string(held_ns) + " ns jumps ahead of the " + sample + " before it (line " +
           std::to_string(last_line) + ", " + std::to_string(last_ns) + " ns) and " +
           (next_line > 0 ? "the row after it (line " + std::to_string(next_line) + ")"
                          : std::string("the data's span")) +
           " does not follow it";
  }

  /// A sample that was kept (stamps increasing).
  void add(TimeNs t_ns) { spacing_.add(t_ns); }
  /// Whether t_ns is so far after last_ns that the next row must confirm it.
  bool isJump(TimeNs last_ns, TimeNs t_ns) const {
    const double limit_s = spacing_.measured() ? std::max(kFloorS, kSpacings * spacing_.spacingS()) : kFloorS;
    // In double: an absurd stamp (INT64_MAX) must not overflow the difference.
    return (static_cast<double>(t_ns) - static_cast<double>(last_ns)) * 1e-9 > limit_s;
  }

 private:
  SampleSpacing spacing_{1.0};
};

}  // namespace skidvio
