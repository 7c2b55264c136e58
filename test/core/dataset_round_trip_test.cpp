// Writer -> reader round trips for every dataset file type: values come back
// bit-exact (poses to 1e-15, through the quaternion).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/sensor_files.h"
#include "core/so3.h"
#include "core/xi_file.h"
#include "support/temp_dir.h"

using namespace skidvio;
using skidvio::test::TempDir;

namespace {

/// Awkward doubles: tiny, huge, negative zero, many digits, plus random ones.
std::vector<double> awkwardValues(std::size_t n) {
  std::vector<double> v = {1e-9, -1e-9,   1.0 / 3.0,         -0.0, 1e300, -2.2250738585072014e-308,
                           0.1,  9.80665, 123456.78901234567};
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> uniform(-50.0, 50.0);
  while (v.size() < n) v.push_back(uniform(rng));
  return v;
}

Pose randomPose(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const Vec3 theta(normal(rng), normal(rng), normal(rng));
  return Pose(Exp(theta), Vec3(100 * normal(rng), 100 * normal(rng), normal(rng)));
}

}  // namespace

TEST_CASE("IMU samples round-trip exactly", "[dataset]") {
  TempDir dir;
  const std::vector<double> values = awkwardValues(60);
  std::vector<ImuSample> written;
  for (std::size_t k = 0; k + 6 <= values.size(); k += 6) {
    ImuSample s;
    s.t_ns = 1403636579758555392 + static_cast<TimeNs>(k) * 5000001;
    s.w_m = Vec3(values[k], values[k + 1], values[k + 2]);
    s.a_m = Vec3(values[k + 3], values[k + 4], values[k + 5]);
    written.push_back(s);
  }
  ImuWriter writer(dir.path() / "imu.csv");
  for (const ImuSample& s : written) writer.write(s);
  writer.close();

  ImuReader reader(dir.path() / "imu.csv", TimestampPolicy::kError);
  const std::vector<ImuSample> read = reader.readAll();
  REQUIRE(read.size() == written.size());
  for (std::size_t k = 0; k < read.size(); ++k) {
    CHECK(read[k].t_ns == written[k].t_ns);
    CHECK(read[k].w_m == written[k].w_m);
    CHECK(read[k].a_m == written[k].a_m);
  }
  CHECK(std::signbit(read[0].a_m.z()));  // -0.0 kept
}

TEST_CASE("Wheel samples round-trip exactly", "[dataset]") {
  TempDir dir;
  const std::vector<double> values = awkwardValues(20);
  WheelWriter writer(dir.path() / "wheel.csv");
  for (std::size_t k = 0; k + 2 <= values.size(); k += 2) {
    writer.write(WheelSample{static_cast<TimeNs>(k) * 10000000, values[k], values[k + 1]});
  }
  writer.close();
  const std::vector<WheelSample> read = WheelReader(dir.path() / "wheel.csv").readAll();
  REQUIRE(read.size() == values.size() / 2);
  for (std::size_t k = 0; k < read.size(); ++k) {
    CHECK(read[k].t_ns == static_cast<TimeNs>(2 * k) * 10000000);
    CHECK(read[k].v_left == values[2 * k]);
    CHECK(read[k].v_right == values[2 * k + 1]);
  }
}

TEST_CASE("Image lists round-trip", "[dataset]") {
  TempDir dir;
  ImageListWriter writer(dir.path() / "cam.csv");
  writer.write(ImageEntry{1403636579763555584, "1403636579763555584.png"});
  writer.write(ImageEntry{1403636579813555456, "sub dir/b.png"});
  writer.close();
  const std::vector<ImageEntry> read = ImageListReader(dir.path() / "cam.csv").readAll();
  REQUIRE(read.size() == 2);
  CHECK(read[0].t_ns == 1403636579763555584);
  CHECK(read[0].filename == "1403636579763555584.png");
  CHECK(read[1].filename == "sub dir/b.png");
}

TEST_CASE("Ground-truth poses round-trip", "[dataset]") {
  TempDir dir;
  std::mt19937 rng(7);
  std::vector<StampedPose> written;
  for (int k = 0; k < 20; ++k) written.push_back(StampedPose{1000000000LL * k + 1, randomPose(rng)});
  written.push_back(StampedPose{1000000000LL * 30, Pose(Exp(Vec3(M_PI, 0, 0)), Vec3::Zero())});  // q_w = 0
  GroundtruthWriter writer(dir.path() / "gt.csv");
  for (const StampedPose& s : written) writer.write(s);
  writer.close();
  const std::vector<StampedPose> read = GroundtruthReader(dir.path() / "gt.csv").readAll();
  REQUIRE(read.size() == written.size());
  for (std::size_t k = 0; k < read.size(); ++k) {
    CHECK(read[k].t_ns == written[k].t_ns);
    CHECK(read[k].T.p == written[k].T.p);
    CHECK((read[k].T.R - written[k].T.R).norm() < 1e-14);
  }
}

TEST_CASE("GPS samples round-trip exactly", "[dataset]") {
  TempDir dir;
  const std::vector<double> values = awkwardValues(30);
  GpsWriter writer(dir.path() / "gps.csv");
  for (std::size_t k = 0; k + 3 <= values.size(); k += 3) {
    writer.write(GpsSample{static_cast<TimeNs>(k), Vec3(values[k], values[k + 1], values[k + 2])});
  }
  writer.close();
  const std::vector<GpsSample> read = GpsReader(dir.path() / "gps.csv").readAll();
  REQUIRE(read.size() == 10);
  for (std::size_t k = 0; k < read.size(); ++k) {
    CHECK(read[k].p_G == Vec3(values[3 * k], values[3 * k + 1], values[3 * k + 2]));
  }
}

TEST_CASE("Stamped xi round-trips with and without sigma columns", "[dataset]") {
  TempDir dir;
  Xi xi;
  xi << 0.031, 0.30000000000000004, -0.27, 0.93, 0.88;
  Vec5 sigma;
  sigma << 1e-9, 0.01, 0.02, 1.0 / 3.0, 0.0;

  XiWriter plain(dir.path() / "xi.csv");
  plain.write(StampedXi{5, xi, std::nullopt});
  plain.write(StampedXi{6, 2 * xi, std::nullopt});
  plain.close();
  const std::vector<StampedXi> read_plain = XiReader(dir.path() / "xi.csv").readAll();
  REQUIRE(read_plain.size() == 2);
  CHECK(read_plain[0].xi == xi);
  CHECK(read_plain[1].xi == 2 * xi);
  CHECK(!read_plain[0].sigma);
  CHECK(dir.read("xi.csv").rfind("#timestamp [ns],X_v [m],Y_l [m],Y_r [m],alpha_l,alpha_r\n", 0) == 0);

  XiWriter with_sigma(dir.path() / "xi_sigma.csv", true);
  with_sigma.write(StampedXi{5, xi, sigma});
  CHECK_THROWS_AS(with_sigma.write(StampedXi{6, xi, std::nullopt}), std::invalid_argument);
  with_sigma.close();
  const std::vector<StampedXi> read_sigma = XiReader(dir.path() / "xi_sigma.csv").readAll();
  REQUIRE(read_sigma.size() == 1);
  CHECK(read_sigma[0].xi == xi);
  REQUIRE(read_sigma[0].sigma);
  CHECK(*read_sigma[0].sigma == sigma);
  CHECK(dir.read("xi_sigma.csv").find("sigma_X_v") != std::string::npos);
}

TEST_CASE("Stamped xi files reject negative sigmas and odd column counts", "[dataset]") {
  TempDir dir;
  const std::string header = "#timestamp [ns],X_v,Y_l,Y_r,alpha_l,alpha_r,s1,s2,s3,s4,s5\n";
  CHECK_THROWS_WITH(XiReader(dir.write("truth/xi.csv", header + "1,0,0.3,-0.3,1,1,0,0,-0.1,0,0\n")).readAll(),
                    Catch::Contains("truth/xi.csv:2") && Catch::Contains("sigma_Y_r"));
  CHECK_THROWS_WITH(XiReader(dir.write("truth/xi.csv", "#timestamp [ns],X_v,Y_l,Y_r,alpha_l\n1,0,0.3,-0.3,1\n")),
                    Catch::Contains("truth/xi.csv:1") && Catch::Contains("6 or 11 columns"));
}

TEST_CASE("Writers refuse what the readers would reject", "[dataset]") {
  TempDir dir;
  WheelWriter writer(dir.path() / "wheel.csv");
  writer.write(WheelSample{10, 0.0, 0.0});
  CHECK_THROWS_AS(writer.write(WheelSample{10, 0.0, 0.0}), std::invalid_argument);  // duplicated
  CHECK_THROWS_AS(writer.write(WheelSample{5, 0.0, 0.0}), std::invalid_argument);   // out of order
  CHECK_THROWS_AS(writer.write(WheelSample{20, std::numeric_limits<double>::quiet_NaN(), 0.0}), std::invalid_argument);
  writer.write(WheelSample{30, 1.0, 1.0});  // a failed row leaves no partial row behind
  writer.close();
  const std::vector<WheelSample> read = WheelReader(dir.path() / "wheel.csv", TimestampPolicy::kError).readAll();
  REQUIRE(read.size() == 2);
  CHECK(read[1].t_ns == 30);

  ImageListWriter images(dir.path() / "cam.csv");
  CHECK_THROWS_AS(images.write(ImageEntry{1, "a,b.png"}), std::invalid_argument);
  CHECK_THROWS_AS(images.write(ImageEntry{-1, "a.png"}), std::invalid_argument);
}
