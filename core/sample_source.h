#pragma once
/// A stream of samples taken one at a time: source(s) fills s and returns
/// true, or false at the end. A dataset reader (stamped_csv.h) is one, so a
/// pass over a 2-hour IMU file holds one line, not 1.3 M samples; a vector
/// is one too (tests, the doctor, which hold their streams anyway).
#include <cstddef>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace skidvio {

template <typename Sample>
using SampleSource = std::function<bool(Sample&)>;

/// The samples of a vector in order; the vector must outlive the source.
template <typename Sample>
SampleSource<Sample> sourceOf(const std::vector<Sample>& samples) {
  return [&samples, i = std::size_t{0}](Sample& s) mutable {
    if (i == samples.size()) return false;
    s = samples[i++];
    return true;
  };
}

/// The rest of a reader's file (StampedCsvReader); the source owns the reader.
template <typename Reader>
SampleSource<typename Reader::Sample> readerSource(Reader reader) {
  auto owned = std::make_shared<Reader>(std::move(reader));
  return [owned](typename Reader::Sample& s) { return owned->next(s); };
}

}  // namespace skidvio
