// One absurd timestamp costs one sample (core/timestamp_jump.h), not the rest
// of the file; a real gap costs nothing.
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/sensor_files.h"
#include "support/temp_dir.h"

using namespace skidvio;
using Catch::Contains;
using skidvio::test::TempDir;

namespace {

const std::string kHeader = "#timestamp [ns],w_x [rad s^-1],w_y,w_z,a_x [m s^-2],a_y,a_z\n";

// 200 Hz rows from 0 to n-1, with the stamps of some rows replaced.
std::string imuRows(int n, const std::vector<std::pair<int, std::string>>& replaced = {}) {
  std::string out = kHeader;
  for (int i = 0; i < n; ++i) {
    std::string stamp = std::to_string(5'000'000LL * i);
    for (const auto& [row, s] : replaced)
      if (row == i) stamp = s;
    out += stamp + ",0.1,0.2,0.3,0.0,0.0,9.81\n";
  }
  return out;
}

std::vector<ImuSample> read(const TempDir& dir, const std::string& content, ReadStats* stats,
                            TimestampPolicy policy = TimestampPolicy::kDropAndWarn) {
  ImuReader reader(dir.write("imu0/data.csv", content), policy);
  std::vector<ImuSample> samples = reader.readAll();
  *stats = reader.stats();
  return samples;
}

}  // namespace

TEST_CASE("timestamp jump: an absurd stamp in the middle costs that row only", "[dataset]") {
  TempDir dir;
  ReadStats stats;
  for (const std::string& absurd : {std::to_string(INT64_MAX), std::string("900000000000")}) {
    INFO("stamp " << absurd);
    const auto samples = read(dir, imuRows(1000, {{400, absurd}}), &stats);
    CHECK(samples.size() == 999);
    CHECK(stats.jumps == 1);
    CHECK(stats.out_of_order == 0);
    CHECK(stats.last_t_ns == 5'000'000LL * 999);
    REQUIRE(stats.warnings.size() == 1);
    // Line 402: the header and 400 rows before it.
    CHECK_THAT(stats.warnings[0], Contains("imu0/data.csv:402") && Contains("jumps ahead") && Contains("line 403"));
  }
}

TEST_CASE("timestamp jump: a real gap is kept, rows after it too", "[dataset]") {
  TempDir dir;
  ReadStats stats;
  // Rows 500.. shifted 30 s later: a driver restart.
  std::vector<std::pair<int, std::string>> shifted;
  for (int i = 500; i < 1000; ++i) shifted.push_back({i, std::to_string(5'000'000LL * i + 30'000'000'000LL)});
  const auto samples = read(dir, imuRows(1000, shifted), &stats);
  CHECK(samples.size() == 1000);
  CHECK(stats.dropped() == 0);
  CHECK(samples[500].t_ns == 5'000'000LL * 500 + 30'000'000'000LL);
  CHECK(samples[501].t_ns == 5'000'000LL * 501 + 30'000'000'000LL);
}

TEST_CASE("timestamp jump: an absurd last row is dropped, an out-of-order row after a held one is dropped alone",
          "[dataset]") {
  TempDir dir;
  ReadStats stats;
  auto samples = read(dir, imuRows(300, {{299, std::to_string(INT64_MAX)}}), &stats);
  CHECK(samples.size() == 299);
  CHECK(stats.jumps == 1);
  // Held row 100 (absurd), row 101 a duplicate of row 99, row 102 back on time.
  samples = read(dir, imuRows(300, {{100, "800000000000"}, {101, std::to_string(5'000'000LL * 99)}}), &stats);
  CHECK(samples.size() == 298);
  CHECK(stats.jumps == 1);
  CHECK(stats.duplicated == 1);
}

TEST_CASE("timestamp jump: under the strict policy the absurd row is an error naming its line", "[dataset]") {
  TempDir dir;
  ReadStats stats;
  CHECK_THROWS_WITH(read(dir, imuRows(1000, {{400, std::to_string(INT64_MAX)}}), &stats, TimestampPolicy::kError),
                    Contains("imu0/data.csv:402") && Contains("jumps ahead"));
}

TEST_CASE("timestamp jump: an absurd stamp right after a real gap costs that row only", "[dataset]") {
  TempDir dir;
  ReadStats stats;
  // Rows 500.. 30 s later (a driver restart), and row 501 absurd.
  std::vector<std::pair<int, std::string>> shifted;
  for (int i = 500; i < 1000; ++i) shifted.push_back({i, std::to_string(5'000'000LL * i + 30'000'000'000LL)});
  shifted.push_back({501, std::to_string(INT64_MAX)});
  const auto samples = read(dir, imuRows(1000, shifted), &stats);
  CHECK(samples.size() == 999);
  CHECK(stats.jumps == 1);
  CHECK(stats.out_of_order == 0);
  CHECK(samples[500].t_ns == 5'000'000LL * 500 + 30'000'000'000LL);
  CHECK(samples[501].t_ns == 5'000'000LL * 502 + 30'000'000'000LL);
}
