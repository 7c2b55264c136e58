// pose_cov.csv: per-keyframe 6x6 pose covariance as its upper triangle.
#include "core/pose_cov_file.h"

#include <catch2/catch.hpp>
#include <string>

#include "core/error.h"
#include "support/temp_dir.h"

using namespace skidvio;
using Catch::Contains;
using skidvio::test::TempDir;

TEST_CASE("pose covariance files round-trip exactly and mirror the upper triangle", "[eval]") {
  TempDir dir;
  const auto path = dir.path() / "pose_cov.csv";
  Mat6 A;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) A(i, j) = 0.1 * std::sin(1.0 + i * 6 + j);
  }
  StampedPoseCovariance a{1000, A * A.transpose() + 1e-4 * Mat6::Identity()};
  StampedPoseCovariance b{2500, Mat6::Identity() * 3.0};
  {
    PoseCovWriter writer(path);
    writer.write(a);
    writer.write(b);
    writer.close();
  }
  PoseCovReader reader(path, TimestampPolicy::kError);
  const std::vector<StampedPoseCovariance> read = reader.readAll();
  REQUIRE(read.size() == 2);
  CHECK(read[0].t_ns == 1000);
  CHECK(read[0].P == a.P);  // shortest round-trip doubles: exact
  CHECK(read[1].P == b.P);
  // The header names the 21 entries P00..P55.
  const std::string header = PoseCovCsvFormat::layout().header;
  CHECK(header.rfind("#timestamp [ns],P00,P01,", 0) == 0);
  CHECK(header.size() > 4);
  CHECK(header.substr(header.size() - 4) == ",P55");
}

TEST_CASE("pose covariance files reject non-covariances and bad rows with file:line", "[eval]") {
  TempDir dir;
  std::string header = PoseCovCsvFormat::layout().header + "\n";
  std::string identity = "5";
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) identity += i == j ? ",1" : ",0";
  }
  const auto good = dir.write("good.csv", header + identity + "\n");
  CHECK(PoseCovReader(good).readAll().size() == 1);

  std::string negative = "6" + identity.substr(1);  // a later stamp
  negative.replace(negative.find(",1"), 2, ",-1");   // P00 = -1
  CHECK_THROWS_WITH(PoseCovReader(dir.write("neg.csv", header + identity + "\n" + negative + "\n")).readAll(),
                    Contains("neg.csv:3") && Contains("non-negative variance P00"));
  std::string correlated = identity;
  correlated.replace(correlated.find(",0"), 2, ",2");  // P01 = 2 > sqrt(1 * 1)
  CHECK_THROWS_WITH(PoseCovReader(dir.write("corr.csv", header + correlated + "\n")).readAll(),
                    Contains("corr.csv:2") && Contains("P01"));
  CHECK_THROWS_AS(PoseCovReader(dir.write("short.csv", header + "5,1,0,0\n")).readAll(), InputError);
  CHECK_THROWS_AS(PoseCovReader(dir.path() / "missing.csv"), InputError);
}
