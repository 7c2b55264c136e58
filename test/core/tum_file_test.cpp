// TUM trajectories: whitespace separated, seconds exact to the nanosecond.
#include "core/tum_file.h"

#include <catch2/catch.hpp>
#include <random>
#include <vector>

#include "core/so3.h"
#include "support/temp_dir.h"

using namespace skidvio;
using Catch::Contains;
using skidvio::test::TempDir;

TEST_CASE("TUM files are read with any whitespace, comments and exact nanoseconds", "[dataset]") {
  TempDir dir;
  const auto path = dir.write("traj.txt",
                              "# timestamp x y z qx qy qz qw\n"
                              "1403636579.763555584 1 2 3 0 0 0 1\n"
                              "\t1403636579.8\t 4  5\t6 0 0 0.7071068 0.7071068  \r\n"
                              "# a comment in between\n"
                              "1403636579.9000000005 0 0 0 0 0 0 1\n"
                              "1403636580 0 0 0 0 0 0 1\n"
                              "1.403636581e9 0 0 0 0 0 0 1\n");
  const std::vector<StampedPose> poses = TumReader(path, TimestampPolicy::kError).readAll();
  REQUIRE(poses.size() == 5);
  CHECK(poses[0].t_ns == 1403636579763555584);
  CHECK(poses[0].T.p == Vec3(1, 2, 3));
  CHECK(poses[0].T.R == Mat3::Identity());
  CHECK(poses[1].t_ns == 1403636579800000000);
  CHECK(poses[1].T.p == Vec3(4, 5, 6));
  CHECK(poses[1].T.R(1, 0) == Approx(1.0));  // qz = qw: 90 deg yaw, normalized
  CHECK((poses[1].T.R.transpose() * poses[1].T.R - Mat3::Identity()).norm() < 1e-12);
  CHECK(poses[2].t_ns == 1403636579900000001);  // the 10th decimal rounds
  CHECK(poses[3].t_ns == 1403636580000000000);
  CHECK(poses[4].t_ns == 1403636581000000000);
}

TEST_CASE("TUM files reject bad quaternions, counts, numbers and negative times with file:line", "[dataset]") {
  TempDir dir;
  CHECK_THROWS_WITH(TumReader(dir.write("t.txt", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1.2\n")).readAll(),
                    Contains("t.txt:2") && Contains("unit quaternion"));
  CHECK_THROWS_WITH(TumReader(dir.write("t.txt", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n")).readAll(),
                    Contains("t.txt:2") && Contains("expected 8 fields, got 7"));
  CHECK_THROWS_WITH(TumReader(dir.write("t.txt", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n3 0 0 0 0 0 0")).readAll(),
                    Contains("t.txt:3") && Contains("truncated"));
  CHECK_THROWS_WITH(TumReader(dir.write("t.txt", "1,0 0 0 0 0 0 1\n")).readAll(), Contains("t.txt:1"));
  CHECK_THROWS_WITH(TumReader(dir.write("t.txt", "-1.5 0 0 0 0 0 0 1\n")).readAll(),
                    Contains("t.txt:1") && Contains("non-negative"));
  CHECK_THROWS_WITH(TumReader(dir.write("t.txt", "# nothing\n")).readAll(), Contains("t.txt:1") && Contains("no data"));
  CHECK_THROWS_WITH(
      TumReader(dir.write("t.txt", "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n"), TimestampPolicy::kError).readAll(),
      Contains("t.txt:2") && Contains("out of order"));
}

TEST_CASE("TUM trajectories round-trip with nanosecond timestamps", "[dataset]") {
  TempDir dir;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<StampedPose> written;
  for (int k = 0; k < 50; ++k) {
    const TimeNs t_ns = 1403636579763555584 + 1000000007LL * k;
    written.push_back({t_ns, Pose(Exp(Vec3(normal(rng), normal(rng), normal(rng))),
                                  Vec3(500 * normal(rng), 500 * normal(rng), normal(rng)))});
  }
  written.push_back({1403636700000000000, Pose()});
  TumWriter writer(dir.path() / "traj.txt");
  for (const StampedPose& s : written) writer.write(s);
  writer.close();
  const std::string text = dir.read("traj.txt");
  CHECK(text.rfind("# timestamp[s] x y z qx qy qz qw\n1403636579.763555584 ", 0) == 0);

  const std::vector<StampedPose> read = TumReader(dir.path() / "traj.txt", TimestampPolicy::kError).readAll();
  REQUIRE(read.size() == written.size());
  for (std::size_t k = 0; k < read.size(); ++k) {
    CHECK(read[k].t_ns == written[k].t_ns);
    CHECK(read[k].T.p == written[k].T.p);
    CHECK((read[k].T.R - written[k].T.R).norm() < 1e-14);
  }
}
