// cam0/tracks.csv: one absurd frame stamp costs that frame (all its rows), not
// the rest of the file (core/timestamp_jump.h); a real gap costs nothing.
#include <catch2/catch.hpp>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/tracks_file.h"
#include "support/temp_dir.h"

using namespace skidvio;
using Catch::Contains;
using skidvio::test::TempDir;

namespace {

constexpr int kFeatures = 3;               // rows per frame
constexpr long long kSpacingNs = 50'000'000;  // 20 Hz

// Frames 0..n-1 at 20 Hz, kFeatures rows each, with the stamps of some frames
// replaced (all of that frame's rows).
std::string trackRows(int n, const std::map<int, std::string>& replaced = {}) {
  std::string out = "#timestamp [ns],feature_id,u [px],v [px]\n";
  for (int i = 0; i < n; ++i) {
    const auto it = replaced.find(i);
    const std::string stamp = it != replaced.end() ? it->second : std::to_string(kSpacingNs * i);
    for (int f = 0; f < kFeatures; ++f) out += stamp + "," + std::to_string(i + f) + ",10,20\n";
  }
  return out;
}

// The first data line of frame i: the header, then kFeatures rows per frame.
std::string lineOfFrame(int i) { return std::to_string(2 + kFeatures * i); }

std::vector<FeatureFrame> readFrames(const TempDir& dir, const std::string& content, ReadStats* stats,
                                     TimestampPolicy policy = TimestampPolicy::kDropAndWarn) {
  TracksReader reader(dir.write("cam0/tracks.csv", content), policy);
  std::vector<FeatureFrame> frames;
  FeatureFrame frame;
  while (reader.next(frame)) frames.push_back(frame);
  *stats = reader.stats();
  return frames;
}

}  // namespace

TEST_CASE("tracks timestamp jump: an absurd frame in the middle costs that frame only", "[dataset]") {
  TempDir dir;
  ReadStats stats;
  for (const std::string& absurd : {std::to_string(INT64_MAX), std::string("900000000000")}) {
    INFO("stamp " << absurd);
    const auto frames = readFrames(dir, trackRows(200, {{100, absurd}}), &stats);
    REQUIRE(frames.size() == 199);
    CHECK(frames[99].t_ns == kSpacingNs * 99);
    CHECK(frames[100].t_ns == kSpacingNs * 101);
    for (const FeatureFrame& f : frames) CHECK(f.features.size() == kFeatures);
    CHECK(stats.jumps == kFeatures);  // every row of the frame
    CHECK(stats.out_of_order == 0);
    CHECK(stats.dropped() == kFeatures);
    CHECK(stats.samples == 199);
    CHECK(stats.last_t_ns == kSpacingNs * 199);
    REQUIRE(stats.warnings.size() == 1);
    CHECK_THAT(stats.warnings[0], Contains("cam0/tracks.csv:" + lineOfFrame(100)) && Contains("jumps ahead") &&
                                      Contains("line " + lineOfFrame(101)) && Contains("3 rows"));
  }
}

TEST_CASE("tracks timestamp jump: a real gap is kept with every row, frames after it too", "[dataset]") {
  TempDir dir;
  ReadStats stats;
  // Frames 100.. 30 s later: a driver restart.
  std::map<int, std::string> shifted;
  for (int i = 100; i < 200; ++i) shifted[i] = std::to_string(kSpacingNs * i + 30'000'000'000LL);
  const auto frames = readFrames(dir, trackRows(200, shifted), &stats);
  REQUIRE(frames.size() == 200);
  CHECK(stats.dropped() == 0);
  CHECK(frames[100].t_ns == kSpacingNs * 100 + 30'000'000'000LL);
  CHECK(frames[101].t_ns == kSpacingNs * 101 + 30'000'000'000LL);
  CHECK(frames[100].features.size() == kFeatures);
  CHECK(frames[101].features.size() == kFeatures);
}

TEST_CASE("tracks timestamp jump: an absurd last frame is dropped, a stale row after a held frame alone",
          "[dataset]") {
  TempDir dir;
  ReadStats stats;
  auto frames = readFrames(dir, trackRows(100, {{99, std::to_string(INT64_MAX)}}), &stats);
  CHECK(frames.size() == 99);
  CHECK(stats.jumps == kFeatures);
  // Held frame 50 (absurd), frame 51 stamped as frame 49 (a repeat), frame 52 back on time.
  frames = readFrames(dir, trackRows(100, {{50, "800000000000"}, {51, std::to_string(kSpacingNs * 49)}}), &stats);
  CHECK(frames.size() == 98);
  CHECK(stats.jumps == kFeatures);
  CHECK(stats.duplicated == kFeatures);
  CHECK(frames[49].t_ns == kSpacingNs * 49);
  CHECK(frames[50].t_ns == kSpacingNs * 52);
}

TEST_CASE("tracks timestamp jump: under the strict policy the absurd frame is an error naming its line",
          "[dataset]") {
  TempDir dir;
  ReadStats stats;
  CHECK_THROWS_WITH(readFrames(dir, trackRows(200, {{100, std::to_string(INT64_MAX)}}), &stats,
                               TimestampPolicy::kError),
                    Contains("cam0/tracks.csv:" + lineOfFrame(100)) && Contains("jumps ahead"));
}

TEST_CASE("tracks timestamp jump: an absurd frame right after a real gap costs that frame only", "[dataset]") {
  TempDir dir;
  ReadStats stats;
  std::map<int, std::string> shifted;
  for (int i = 100; i < 200; ++i) shifted[i] = std::to_string(kSpacingNs * i + 30'000'000'000LL);
  shifted[101] = std::to_string(INT64_MAX);
  const auto frames = readFrames(dir, trackRows(200, shifted), &stats);
  REQUIRE(frames.size() == 199);
  CHECK(stats.jumps == kFeatures);
  CHECK(stats.out_of_order == 0);
  CHECK(frames[100].t_ns == kSpacingNs * 100 + 30'000'000'000LL);
  CHECK(frames[101].t_ns == kSpacingNs * 102 + 30'000'000'000LL);
}
