// cam0/tracks.csv: rows grouped into frames, streamed, validated.
#include "core/tracks_file.h"

#include <catch2/catch.hpp>
#include <stdexcept>
#include <vector>

#include "support/temp_dir.h"

using namespace skidvio;
using Catch::Contains;
using skidvio::test::TempDir;

namespace {
const std::string kHeader = "#timestamp [ns],feature_id,u [px],v [px]\n";

std::vector<FeatureFrame> readFrames(const TempDir& dir, const std::string& content,
                                     TimestampPolicy policy = TimestampPolicy::kDropAndWarn,
                                     ReadStats* stats = nullptr) {
  TracksReader reader(dir.write("cam0/tracks.csv", content), policy);
  std::vector<FeatureFrame> frames;
  FeatureFrame frame;
  while (reader.next(frame)) frames.push_back(frame);
  if (stats != nullptr) *stats = reader.stats();
  return frames;
}
}  // namespace

TEST_CASE("Tracks rows are grouped into one frame per timestamp", "[dataset]") {
  TempDir dir;
  ReadStats stats;
  const auto frames = readFrames(dir, kHeader + "100,1,10.5,20.5\n100,2,11,21\n200,1,12,22\n300,3,1,2\n300,4,3,4\n",
                                 TimestampPolicy::kError, &stats);
  REQUIRE(frames.size() == 3);
  CHECK(frames[0].t_ns == 100);
  REQUIRE(frames[0].features.size() == 2);
  CHECK(frames[0].features[0].feature_id == 1);
  CHECK(frames[0].features[0].uv == Vec2(10.5, 20.5));
  CHECK(frames[0].features[1].feature_id == 2);
  CHECK(frames[1].features.size() == 1);
  CHECK(frames[2].features[1].feature_id == 4);
  CHECK(stats.samples == 3);
  CHECK(stats.data_rows == 5);
}

TEST_CASE("A tracks timestamp that reappears later is out of order", "[dataset]") {
  TempDir dir;
  const std::string content = kHeader + "100,1,1,1\n200,1,2,2\n100,2,3,3\n100,3,3,3\n300,1,4,4\n";
  CHECK_THROWS_WITH(readFrames(dir, content, TimestampPolicy::kError),
                    Contains("cam0/tracks.csv:4") && Contains("out of order"));
  ReadStats stats;
  const auto frames = readFrames(dir, content, TimestampPolicy::kDropAndWarn, &stats);
  REQUIRE(frames.size() == 3);
  CHECK(frames[1].t_ns == 200);
  CHECK(frames[1].features.size() == 1);
  CHECK(frames[2].t_ns == 300);
  CHECK(stats.out_of_order == 2);
  REQUIRE(stats.warnings.size() == 2);
  CHECK_THAT(stats.warnings[0], Contains("cam0/tracks.csv:4"));
  CHECK_THAT(stats.warnings[1], Contains("cam0/tracks.csv:5"));
}

TEST_CASE("A feature_id twice in one frame is an error or dropped", "[dataset]") {
  TempDir dir;
  const std::string content = kHeader + "100,1,1,1\n100,7,2,2\n100,7,3,3\n200,7,4,4\n";
  CHECK_THROWS_WITH(readFrames(dir, content, TimestampPolicy::kError),
                    Contains("cam0/tracks.csv:4") && Contains("feature_id 7 again"));
  ReadStats stats;
  const auto frames = readFrames(dir, content, TimestampPolicy::kDropAndWarn, &stats);
  REQUIRE(frames.size() == 2);
  REQUIRE(frames[0].features.size() == 2);
  CHECK(frames[0].features[1].uv == Vec2(2, 2));  // the first one is kept
  CHECK(frames[1].features[0].feature_id == 7);   // the same id in the next frame is fine
  CHECK(stats.duplicate_ids == 1);
  REQUIRE(stats.warnings.size() == 1);
  CHECK_THAT(stats.warnings[0], Contains("cam0/tracks.csv:4"));
}

TEST_CASE("Tracks rows are validated like every other file", "[dataset]") {
  TempDir dir;
  CHECK_THROWS_WITH(readFrames(dir, kHeader + "100,1,1,1\n100,x,2,2\n"),
                    Contains("cam0/tracks.csv:3") && Contains("feature_id"));
  CHECK_THROWS_WITH(readFrames(dir, kHeader + "100,1,1,nan\n"), Contains("cam0/tracks.csv:2") && Contains("v"));
  CHECK_THROWS_WITH(readFrames(dir, kHeader), Contains("cam0/tracks.csv:1") && Contains("no data"));
  CHECK_THROWS_WITH(readFrames(dir, kHeader + "100,1,1,1\n200,1,2"),
                    Contains("cam0/tracks.csv:3") && Contains("truncated"));
}

TEST_CASE("The tracks reader streams frame by frame", "[dataset]") {
  TempDir dir;
  TracksReader reader(dir.write("cam0/tracks.csv", kHeader + "100,1,1,1\n100,2,1,1\n200,1,1,1\n300,1,1,1\nbad\n"));
  FeatureFrame frame;
  REQUIRE(reader.next(frame));
  CHECK(frame.t_ns == 100);
  REQUIRE(reader.next(frame));
  CHECK(frame.t_ns == 200);
  CHECK(frame.features.size() == 1);
  // The frame at 300 needs one row of look-ahead, which is the broken line.
  CHECK_THROWS_WITH(reader.next(frame), Contains("cam0/tracks.csv:6"));
}

TEST_CASE("Feature frames round-trip through the tracks writer", "[dataset]") {
  TempDir dir;
  std::vector<FeatureFrame> written(3);
  written[0] = {1403636579763555584, {{1, Vec2(0.1, 399.9)}, {5, Vec2(1.0 / 3.0, 2e-9)}}};
  written[1] = {1403636579863555584, {}};  // empty: not written
  written[2] = {1403636579963555584, {{5, Vec2(639.5, 0.0)}, {9000000000, Vec2(-1.5, 400.25)}}};
  TracksWriter writer(dir.path() / "tracks.csv");
  for (const FeatureFrame& f : written) writer.write(f);
  CHECK_THROWS_AS(writer.write(written[2]), std::invalid_argument);  // not after the last frame
  CHECK_THROWS_AS(writer.write(FeatureFrame{1403636580000000000, {{1, Vec2(0, 0)}, {1, Vec2(1, 1)}}}),
                  std::invalid_argument);  // duplicate id
  writer.close();

  TracksReader reader(dir.path() / "tracks.csv", TimestampPolicy::kError);
  FeatureFrame frame;
  for (std::size_t k : {std::size_t{0}, std::size_t{2}}) {
    REQUIRE(reader.next(frame));
    CHECK(frame.t_ns == written[k].t_ns);
    REQUIRE(frame.features.size() == written[k].features.size());
    for (std::size_t i = 0; i < frame.features.size(); ++i) {
      CHECK(frame.features[i].feature_id == written[k].features[i].feature_id);
      CHECK(frame.features[i].uv == written[k].features[i].uv);
    }
  }
  CHECK_FALSE(reader.next(frame));
}
