#include "core/tracks_file.h"

#include <stdexcept>
#include <utility>

#include "core/error.h"

namespace skidvio {

const CsvLayout& tracksCsvLayout() {
  static const CsvLayout kLayout{"#timestamp [ns],feature_id,u [px],v [px]", {4}};
  return kLayout;
}

TracksReader::TracksReader(const std::filesystem::path& path, TimestampPolicy policy)
    : csv_(path, tracksCsvLayout()), check_(policy) {}

TracksReader::Observation TracksReader::parse(const CsvRow& row) {
  Observation o;
  o.t_ns = row.timestampNs(0);
  o.feature.feature_id = row.integer(1, "feature_id");
  o.feature.uv = Vec2(row.real(2, "u"), row.real(3, "v"));
  return o;
}

bool TracksReader::next(FeatureFrame& frame) {
  while (const CsvRow* row = csv_.next()) {
    ++stats_.data_rows;
    const Observation o = parse(*row);
    if (has_open_ && o.t_ns == open_.t_ns) {
      addToOpen(o, *row);
      continue;
    }
    if (has_open_ && open_held_) {
      if (o.t_ns <= check_.lastNs()) {
        // At or before the last frame: says nothing about the held one, is
        // dropped alone (accept counts it, or throws) and the held frame waits.
        check_.accept(o.t_ns, *row, stats_);
        continue;
      }
      if (o.t_ns > open_.t_ns) {
        // A real gap: the held frame is kept, and this row ends it as any other.
        check_.acceptConfirmed(open_.t_ns, open_line_);
        jump_.add(open_.t_ns);
        open_held_ = false;
      } else {
        // Back between the last frame and the held one: a glitch; this row
        // starts a frame after the last one.
        dropHeld(row->line());
      }
    }
    const bool jumped = check_.hasLast() && o.t_ns > check_.lastNs() && jump_.isJump(check_.lastNs(), o.t_ns);
    if (!jumped && !check_.accept(o.t_ns, *row, stats_)) continue;  // a timestamp from the past
    if (!jumped) jump_.add(o.t_ns);
    const bool closes = has_open_;
    if (closes) deliverOpen(frame);
    open(o, *row, jumped);
    if (closes) return true;
  }
  if (has_open_ && open_held_) {
    // The last frame jumped and no row tells what it was.
    if (TimestampJumpLimit::keepsFinalJump(check_.lastNs(), open_.t_ns, stats_.spanNs())) {
      check_.acceptConfirmed(open_.t_ns, open_line_);
      open_held_ = false;
    } else {
      dropHeld(0);
    }
  }
  if (!has_open_) return false;
  deliverOpen(frame);
  return true;
}

void TracksReader::open(const Observation& o, const CsvRow& row, bool held) {
  open_.t_ns = o.t_ns;
  open_.features.clear();
  open_.features.push_back(o.feature);
  ids_in_frame_.clear();
  ids_in_frame_.insert(o.feature.feature_id);
  has_open_ = true;
  open_held_ = held;
  open_line_ = row.line();
  open_rows_ = 1;
}

void TracksReader::addToOpen(const Observation& o, const CsvRow& row) {
  if (ids_in_frame_.insert(o.feature.feature_id).second) {
    open_.features.push_back(o.feature);
    ++open_rows_;
    return;
  }
  const std::string problem = "expected each feature_id once per frame, got feature_id " +
                              std::to_string(o.feature.feature_id) + " again in the frame at " +
                              std::to_string(open_.t_ns) + " ns";
  if (check_.policy() == TimestampPolicy::kError) row.fail(problem);
  ++stats_.duplicate_ids;
  stats_.warn(InputError(row.file(), row.line(), problem + "; row dropped").what());
}

void TracksReader::deliverOpen(FeatureFrame& frame) {
  stats_.noteSample(open_.t_ns);
  frame.t_ns = open_.t_ns;
  std::swap(frame.features, open_.features);  // both buffers keep their capacity
  has_open_ = false;
}

void TracksReader::dropHeld(std::size_t next_line) {
  const std::string problem =
      TimestampJumpLimit::glitchProblem("frame", open_.t_ns, check_.lastLine(), check_.lastNs(), next_line);
  has_open_ = false;
  if (check_.policy() == TimestampPolicy::kError) throw InputError(csv_.file(), open_line_, problem);
  stats_.jumps += open_rows_;
  stats_.warn(InputError(csv_.file(), open_line_, problem + "; frame of " + std::to_string(open_rows_) +
                                                      (open_rows_ == 1 ? " row" : " rows") + " dropped")
                  .what());
}

TracksWriter::TracksWriter(const std::filesystem::path& path) : csv_(path, tracksCsvLayout().header) {}

void TracksWriter::write(const FeatureFrame& frame) {
  if (frame.features.empty()) return;
  if (frame.t_ns < 0 || (has_last_ && frame.t_ns <= last_t_ns_)) {
    throw std::invalid_argument(csv_.file() + ": frame timestamps must be non-negative and strictly increasing, got " +
                                std::to_string(frame.t_ns) + " after " + std::to_string(last_t_ns_));
  }
  ids_in_frame_.clear();
  for (const FeatureObservation& f : frame.features) {
    if (!ids_in_frame_.insert(f.feature_id).second) {
      throw std::invalid_argument(csv_.file() + ": feature_id " + std::to_string(f.feature_id) +
                                  " twice in the frame at " + std::to_string(frame.t_ns) + " ns");
    }
    if (!f.uv.allFinite()) throw std::invalid_argument(csv_.file() + ": refusing to write a non-finite pixel");
  }
  for (const FeatureObservation& f : frame.features) {
    csv_.addInt(frame.t_ns).addInt(f.feature_id).addReal(f.uv.x()).addReal(f.uv.y());
    csv_.endRow();
  }
  has_last_ = true;
  last_t_ns_ = frame.t_ns;
}

}  // namespace skidvio
