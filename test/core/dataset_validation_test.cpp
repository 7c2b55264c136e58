// Strict validation of the dataset files (docs/dataset_format.md): every bad
// input throws InputError naming the file and the line.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/sensor_files.h"
#include "support/temp_dir.h"

using namespace skidvio;
using Catch::Contains;
using skidvio::test::TempDir;

namespace {

const std::string kImuHeader = "#timestamp [ns],w_x [rad s^-1],w_y,w_z,a_x [m s^-2],a_y,a_z\n";
const std::string kRow1 = "1000,0.1,0.2,0.3,0.0,0.0,9.81\n";
const std::string kRow2 = "2000,0.1,0.2,0.3,0.0,0.0,9.81\n";

/// Writes imu0/data.csv with content and reads it all under policy.
std::vector<ImuSample> readImu(const TempDir& dir, const std::string& content,
                               TimestampPolicy policy = TimestampPolicy::kDropAndWarn, ReadStats* stats = nullptr) {
  ImuReader reader(dir.write("imu0/data.csv", content), policy);
  std::vector<ImuSample> samples = reader.readAll();
  if (stats != nullptr) *stats = reader.stats();
  return samples;
}

}  // namespace

TEST_CASE("A well-formed IMU file is read with comments and blank lines skipped", "[dataset]") {
  TempDir dir;
  ReadStats stats;
  const auto samples =
      readImu(dir, kImuHeader + "# a comment\n\n" + kRow1 + "  \n" + kRow2, TimestampPolicy::kDropAndWarn, &stats);
  REQUIRE(samples.size() == 2);
  CHECK(samples[0].t_ns == 1000);
  CHECK(samples[1].t_ns == 2000);
  CHECK(samples[0].w_m == Vec3(0.1, 0.2, 0.3));
  CHECK(samples[0].a_m == Vec3(0.0, 0.0, 9.81));
  CHECK(stats.samples == 2);
  CHECK(stats.dropped() == 0);
  CHECK(stats.warnings.empty());
  CHECK(stats.spanNs() == 1000);
}

TEST_CASE("The EuRoC imu0 header and rows are accepted", "[dataset]") {
  TempDir dir;
  const std::string euroc =
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
      "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n"
      "1403636579758555392,-0.099134701513277898,0.14032447186034408,0.028797932657906435,8.1476917083333333,"
      "-0.37592158333333331,-2.4026292499999999\n";
  const auto samples = readImu(dir, euroc);
  REQUIRE(samples.size() == 1);
  CHECK(samples[0].t_ns == 1403636579758555392);
  CHECK(samples[0].w_m.x() == -0.099134701513277898);
  CHECK(samples[0].a_m.z() == -2.4026292499999999);
}

TEST_CASE("CRLF line endings are accepted silently", "[dataset]") {
  TempDir dir;
  ReadStats stats;
  const auto samples = readImu(dir,
                               "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\r\n1000,0.1,0.2,0.3,0,0,9.81\r\n"
                               "2000,0.1,0.2,0.3,0,0,9.5\r\n",
                               TimestampPolicy::kDropAndWarn, &stats);
  REQUIRE(samples.size() == 2);
  CHECK(samples[1].a_m.z() == 9.5);
  CHECK(stats.warnings.empty());
}

TEST_CASE("A header with the wrong column count is rejected", "[dataset]") {
  TempDir dir;
  CHECK_THROWS_WITH(
      readImu(dir, "#timestamp [ns],w_x,w_y,w_z\n" + kRow1),
      Contains("imu0/data.csv:1") && Contains("expected a header with 7 columns") && Contains("got 4 columns"));
}

TEST_CASE("A header whose first column is not the timestamp is rejected", "[dataset]") {
  TempDir dir;
  CHECK_THROWS_WITH(readImu(dir, "#time,w_x,w_y,w_z,a_x,a_y,a_z\n" + kRow1),
                    Contains("imu0/data.csv:1") && Contains("timestamp") && Contains("got 'time'"));
}

TEST_CASE("A file without a header is rejected", "[dataset]") {
  TempDir dir;
  CHECK_THROWS_WITH(readImu(dir, "\n" + kRow1), Contains("imu0/data.csv:2") && Contains("expected a header line"));
}

TEST_CASE("A row with the wrong column count is rejected", "[dataset]") {
  TempDir dir;
  CHECK_THROWS_WITH(readImu(dir, kImuHeader + kRow1 + "# comment\n1500,0.1,0.2,0.3,0,0\n"),
                    Contains("imu0/data.csv:4") && Contains("expected 7 fields") && Contains("got 6"));
  CHECK_THROWS_WITH(readImu(dir, kImuHeader + "1000,0.1,0.2,0.3,0,0,9.81,\n"),
                    Contains("imu0/data.csv:2") && Contains("got 8"));
}

TEST_CASE("A non-numeric or empty field is rejected, naming the column", "[dataset]") {
  TempDir dir;
  CHECK_THROWS_WITH(readImu(dir, kImuHeader + kRow1 + "2000,0.1,abc,0.3,0,0,9.81\n"),
                    Contains("imu0/data.csv:3") && Contains("expected a number for w_y, got 'abc'"));
  CHECK_THROWS_WITH(readImu(dir, kImuHeader + "1000,0.1,0.2,0.3,0,,9.81\n"),
                    Contains("imu0/data.csv:2") && Contains("a_y, got an empty field"));
  CHECK_THROWS_WITH(readImu(dir, kImuHeader + "1000,0.1 0.2,0.2,0.3,0,0,9.81\n"),
                    Contains("imu0/data.csv:2") && Contains("w_x"));
  CHECK_THROWS_WITH(readImu(dir, kImuHeader + "10x0,0.1,0.2,0.3,0,0,9.81\n"),
                    Contains("imu0/data.csv:2") && Contains("expected an integer for timestamp"));
  CHECK_THROWS_WITH(readImu(dir, kImuHeader + "1000.5,0.1,0.2,0.3,0,0,9.81\n"),
                    Contains("imu0/data.csv:2") && Contains("expected an integer for timestamp"));
}

TEST_CASE("NaN and infinite values are rejected", "[dataset]") {
  TempDir dir;
  CHECK_THROWS_WITH(readImu(dir, kImuHeader + kRow1 + "2000,nan,0.2,0.3,0,0,9.81\n"),
                    Contains("imu0/data.csv:3") && Contains("expected a finite number for w_x, got 'nan'"));
  CHECK_THROWS_WITH(readImu(dir, kImuHeader + "1000,0.1,0.2,0.3,0,-inf,9.81\n"),
                    Contains("imu0/data.csv:2") && Contains("a_y"));
  CHECK_THROWS_WITH(readImu(dir, kImuHeader + "1000,0.1,0.2,1e999,0,0,9.81\n"),
                    Contains("imu0/data.csv:2") && Contains("w_z") && Contains("range"));
}

TEST_CASE("An integer overflowing int64 is rejected", "[dataset]") {
  TempDir dir;
  CHECK_THROWS_WITH(readImu(dir, kImuHeader + "99999999999999999999,0.1,0.2,0.3,0,0,9.81\n"),
                    Contains("imu0/data.csv:2") && Contains("int64"));
}

TEST_CASE("A negative timestamp is rejected", "[dataset]") {
  TempDir dir;
  CHECK_THROWS_WITH(readImu(dir, kImuHeader + "-5,0.1,0.2,0.3,0,0,9.81\n"),
                    Contains("imu0/data.csv:2") && Contains("non-negative timestamp") && Contains("'-5'"));
}

TEST_CASE("An empty file or one without data rows is rejected", "[dataset]") {
  TempDir dir;
  CHECK_THROWS_WITH(readImu(dir, ""), Contains("imu0/data.csv:1") && Contains("got an empty file"));
  CHECK_THROWS_WITH(readImu(dir, kImuHeader), Contains("imu0/data.csv:1") && Contains("at least one data row"));
  CHECK_THROWS_WITH(readImu(dir, kImuHeader + "# only a comment\n\n"),
                    Contains("imu0/data.csv:3") && Contains("at least one data row"));
}

TEST_CASE("A truncated last line is rejected and called truncated", "[dataset]") {
  TempDir dir;
  SECTION("too few fields") {
    CHECK_THROWS_WITH(readImu(dir, kImuHeader + kRow1 + kRow2 + "3000,0.1,0.2"),
                      Contains("imu0/data.csv:4") && Contains("got 3") && Contains("truncated"));
  }
  SECTION("a field cut") {
    CHECK_THROWS_WITH(readImu(dir, kImuHeader + kRow1 + kRow2 + "3000,0.1,0.2,0.3,0,0,9.8e"),
                      Contains("imu0/data.csv:4") && Contains("'9.8e'") && Contains("truncated"));
  }
  SECTION("a complete last line without end of line is fine") {
    CHECK(readImu(dir, kImuHeader + kRow1 + "3000,0.1,0.2,0.3,0,0,9.8").size() == 2);
  }
  SECTION("a bad line that is not the last is not called truncated") {
    CHECK_THROWS_WITH(readImu(dir, kImuHeader + "3000,0.1,0.2\n" + kRow2),
                      Contains("imu0/data.csv:2") && !Contains("truncated"));
  }
}

TEST_CASE("Duplicated timestamps: an error or dropped with a counted warning", "[dataset]") {
  TempDir dir;
  const std::string content = kImuHeader + kRow1 + kRow2 + "2000,0.5,0.5,0.5,0,0,9.81\n3000,0,0,0,0,0,9.81\n";
  CHECK_THROWS_WITH(readImu(dir, content, TimestampPolicy::kError),
                    Contains("imu0/data.csv:4") && Contains("duplicated") && Contains("after 2000 ns (line 3)"));
  ReadStats stats;
  const auto samples = readImu(dir, content, TimestampPolicy::kDropAndWarn, &stats);
  REQUIRE(samples.size() == 3);
  CHECK(samples[1].w_m.x() == 0.1);  // the first of the duplicates is kept
  CHECK(samples[2].t_ns == 3000);
  CHECK(stats.duplicated == 1);
  CHECK(stats.out_of_order == 0);
  CHECK(stats.data_rows == 4);
  REQUIRE(stats.warnings.size() == 1);
  CHECK_THAT(stats.warnings[0], Contains("imu0/data.csv:4") && Contains("dropped"));
}

TEST_CASE("Out-of-order timestamps: an error or dropped with a counted warning", "[dataset]") {
  TempDir dir;
  const std::string content = kImuHeader + kRow1 + kRow2 + "1500,0,0,0,0,0,9.81\n3000,0,0,0,0,0,9.81\n";
  CHECK_THROWS_WITH(readImu(dir, content, TimestampPolicy::kError),
                    Contains("imu0/data.csv:4") && Contains("out of order"));
  ReadStats stats;
  const auto samples = readImu(dir, content, TimestampPolicy::kDropAndWarn, &stats);
  REQUIRE(samples.size() == 3);
  CHECK(samples[2].t_ns == 3000);
  CHECK(stats.out_of_order == 1);
  REQUIRE(stats.warnings.size() == 1);
  CHECK_THAT(stats.warnings[0], Contains("imu0/data.csv:4") && Contains("out of order"));
}

TEST_CASE("Only the first warnings are kept, all are counted", "[dataset]") {
  TempDir dir;
  std::string content = kImuHeader + "1000000,0,0,0,0,0,9.81\n";
  const std::size_t n_bad = ReadStats::kMaxWarnings + 5;
  for (std::size_t k = 0; k < n_bad; ++k) content += std::to_string(k) + ",0,0,0,0,0,9.81\n";
  ReadStats stats;
  CHECK(readImu(dir, content, TimestampPolicy::kDropAndWarn, &stats).size() == 1);
  CHECK(stats.out_of_order == n_bad);
  CHECK(stats.warning_count == n_bad);
  CHECK(stats.warnings.size() == ReadStats::kMaxWarnings);
  CHECK_THAT(stats.warnings.front(), Contains("imu0/data.csv:3"));
}

TEST_CASE("The reader streams: it yields early samples before reaching a broken line", "[dataset]") {
  TempDir dir;
  std::string content = kImuHeader + kRow1 + kRow2;
  // Far more than any stream buffer of good rows after the first two, then garbage.
  for (int k = 3; k < 3000; ++k) content += std::to_string(k * 1000) + ",0.1,0.2,0.3,0,0,9.81\n";
  content += "broken line\n";
  ImuReader reader(dir.write("imu0/data.csv", content));
  ImuSample s;
  REQUIRE(reader.next(s));
  CHECK(s.t_ns == 1000);
  REQUIRE(reader.next(s));
  CHECK(s.t_ns == 2000);
  int good = 2;
  CHECK_THROWS_WITH(
      [&] {
        while (reader.next(s)) ++good;
      }(),
      Contains("imu0/data.csv:3001") && Contains("expected 7 fields"));
  CHECK(good == 2999);
}

TEST_CASE("A moved reader keeps streaming and naming its file", "[dataset]") {
  TempDir dir;
  ImuReader first(dir.write("imu0/data.csv", kImuHeader + kRow1 + kRow2 + "3000,x,0,0,0,0,9.81\n"));
  ImuSample s;
  REQUIRE(first.next(s));
  ImuReader moved = std::move(first);
  REQUIRE(moved.next(s));
  CHECK(s.t_ns == 2000);
  CHECK_THROWS_WITH(moved.next(s), Contains("imu0/data.csv:4") && Contains("w_x"));
}

TEST_CASE("A missing file is an InputError naming it", "[dataset]") {
  TempDir dir;
  CHECK_THROWS_WITH(WheelReader(dir.path() / "wheel0/data.csv"), Contains("wheel0/data.csv"));
  CHECK_THROWS_AS(WheelReader(dir.path() / "wheel0/data.csv"), InputError);
}

TEST_CASE("Wheel, image-list, gps and groundtruth files are validated by the same rules", "[dataset]") {
  TempDir dir;
  CHECK_THROWS_WITH(WheelReader(dir.write("wheel0/data.csv", "#timestamp [ns],v_left,v_right\n1,0.5\n")).readAll(),
                    Contains("wheel0/data.csv:2") && Contains("expected 3 fields"));
  CHECK_THROWS_WITH(ImageListReader(dir.write("cam0/data.csv", "#timestamp [ns],filename\n1, \n")).readAll(),
                    Contains("cam0/data.csv:2") && Contains("filename"));
  CHECK_THROWS_WITH(GpsReader(dir.write("gps0/data.csv", "#timestamp [ns],p_x,p_y,p_z\n1,0,inf,0\n")).readAll(),
                    Contains("gps0/data.csv:2") && Contains("p_y"));
  const auto gt = dir.write("groundtruth/data.csv",
                            "#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z\n1,0,0,0,1,0,0,0\n2,0,0,0,2,0,0,0\n");
  CHECK_THROWS_WITH(GroundtruthReader(gt).readAll(),
                    Contains("groundtruth/data.csv:3") && Contains("unit quaternion") && Contains("norm 2"));
}

TEST_CASE("Ground-truth quaternions slightly off unit norm are normalized", "[dataset]") {
  TempDir dir;
  const auto gt =
      dir.write("groundtruth/data.csv", "#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z\n1,1,2,3,0.7074,0,0,0.7074\n");
  const auto poses = GroundtruthReader(gt).readAll();
  REQUIRE(poses.size() == 1);
  CHECK(poses[0].T.p == Vec3(1, 2, 3));
  CHECK((poses[0].T.R.transpose() * poses[0].T.R - Mat3::Identity()).norm() < 1e-12);
  CHECK(poses[0].T.R(1, 0) == Approx(1.0));  // 90 deg about z
}

TEST_CASE("An image name that leaves cam0/data/ is an error naming the line", "[dataset]") {
  TempDir dir;
  for (const std::string& name : {std::string("../../etc/hostname"), std::string("/etc/hostname"),
                                  std::string("sub/../../x.png")}) {
    INFO(name);
    CHECK_THROWS_WITH(
        ImageListReader(dir.write("cam0/data.csv", "#timestamp [ns],filename\n1,a.png\n2," + name + "\n")).readAll(),
        Contains("cam0/data.csv:3") && Contains("leaves cam0/data/"));
  }
  // Names inside it, also in subfolders, are fine.
  const auto ok = ImageListReader(dir.write("cam0/data.csv", "#timestamp [ns],filename\n1,a.png\n2,left/b.png\n"))
                      .readAll();
  CHECK(ok.size() == 2);
}
