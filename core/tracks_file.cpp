#include "core/tracks_file.h"

#include <stdexcept>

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
  // The first frame starts at the first row; later ones at the pending row.
  while (!has_pending_) {
    const CsvRow* row = csv_.next();
    if (row == nullptr) return false;
    ++stats_.data_rows;
    Observation o = parse(*row);
    if (check_.accept(o.t_ns, *row, stats_)) {
      pending_ = o;
      has_pending_ = true;
    }
  }
  frame.t_ns = pending_.t_ns;
  frame.features.clear();
  frame.features.push_back(pending_.feature);
  ids_in_frame_.clear();
  ids_in_frame_.insert(pending_.feature.feature_id);
  has_pending_ = false;

  while (const CsvRow* row = csv_.next()) {
    ++stats_.data_rows;
    const Observation o = parse(*row);
    if (o.t_ns == frame.t_ns) {
      if (ids_in_frame_.insert(o.feature.feature_id).second) {
        frame.features.push_back(o.feature);
        continue;
      }
      const std::string problem = "expected each feature_id once per frame, got feature_id " +
                                  std::to_string(o.feature.feature_id) + " again in the frame at " +
                                  std::to_string(frame.t_ns) + " ns";
      if (check_.policy() == TimestampPolicy::kError) row->fail(problem);
      ++stats_.duplicate_ids;
      stats_.warn(InputError(row->file(), row->line(), problem + "; row dropped").what());
      continue;
    }
    if (!check_.accept(o.t_ns, *row, stats_)) continue;  // a timestamp from the past
    pending_ = o;
    has_pending_ = true;
    break;
  }
  stats_.noteSample(frame.t_ns);
  return true;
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
