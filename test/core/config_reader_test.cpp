// The strict config reader and writer (core/config_reader.h), through small
// documents and through the robot config's readers.
#include <catch2/catch.hpp>

#include <random>

#include "config_test_support.h"
#include "core/config_file.h"
#include "core/config_reader.h"

using namespace skidvio;
using skidvio::test::insertAfter;
using skidvio::test::minimalConfig;
using skidvio::test::replaceLine;

namespace {

/// The InputError that parsing `text` as "test.yaml" throws (fails the test if none).
InputError parseError(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parseConfig(text, "test.yaml", overrides);
  } catch (const InputError& e) {
    return e;
  }
  FAIL("expected an InputError");
  return InputError("", "");
}

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

}  // namespace

TEST_CASE("config: the minimal config loads", "[config]") {
  const SkidvioConfig config = parseConfig(minimalConfig(), "test.yaml");
  CHECK(config.robot.kinematics.track_width == 0.4);
  CHECK(config.robot.camera.intrinsics.fy == 410.0);
  CHECK(config.robot.camera.intrinsics.height == 480);
}

TEST_CASE("config: an unknown key names key path, file, line and the valid keys", "[config]") {
  // Line 3: a typo of gyroscope_noise_density inside imu.
  const InputError e = parseError(insertAfter(minimalConfig(), 2, "  gyroscope_noise_densty: 1e-4"));
  CHECK(e.file() == "test.yaml");
  CHECK(e.line() == 3);
  CHECK_THAT(e.what(), StartsWith("test.yaml:3: unknown key 'imu.gyroscope_noise_densty'"));
  CHECK_THAT(e.what(), Contains("valid in 'imu': rate_hz, gyroscope_noise_density"));
  CHECK_THAT(e.what(), Contains("did you mean 'imu.gyroscope_noise_density'?"));
}

TEST_CASE("config: every unknown key is reported, at top level and nested", "[config]") {
  std::string text = insertAfter(minimalConfig(), 0, "filter:\n  max_clones: 11");  // lines 1-2
  text = insertAfter(text, 6, "  track_widht: 0.4");                                   // line 7, in kinematics
  const InputError e = parseError(text);
  CHECK(e.line() == 1);
  const std::string what = e.what();
  CHECK_THAT(what, StartsWith("test.yaml:1: unknown key 'filter' (valid: imu, wheels, kinematics, camera, T_I_O, "
                              "dataset)"));
  CHECK_THAT(what, Contains("\ntest.yaml:7: unknown key 'kinematics.track_widht'"));
  CHECK_THAT(what, Contains("did you mean 'kinematics.track_width'?"));
}

TEST_CASE("config: a duplicated key is an error naming both lines", "[config]") {
  const InputError e = parseError(insertAfter(minimalConfig(), 2, "  rate_hz: 400"));
  CHECK(e.line() == 3);
  CHECK_THAT(e.what(), Contains("duplicate key 'imu.rate_hz' (first given on line 2)"));
}

TEST_CASE("config: a wrong type names key path, file and line", "[config]") {
  SECTION("a word for a number") {
    const InputError e = parseError(replaceLine(minimalConfig(), 2, "  rate_hz: fast"));
    CHECK(std::string(e.what()) == "test.yaml:2: imu.rate_hz: expected a number, got 'fast'");
  }
  SECTION("a quoted number") {
    const InputError e = parseError(replaceLine(minimalConfig(), 2, "  rate_hz: \"200\""));
    CHECK_THAT(e.what(), Contains("imu.rate_hz: expected a number, got the quoted string '200'"));
  }
  SECTION("a list for a number") {
    const InputError e = parseError(replaceLine(minimalConfig(), 2, "  rate_hz: [200]"));
    CHECK_THAT(e.what(), Contains("imu.rate_hz: expected a number, got a list of 1 values"));
  }
  SECTION("no value") {
    const InputError e = parseError(replaceLine(minimalConfig(), 2, "  rate_hz:"));
    CHECK(std::string(e.what()) == "test.yaml:2: imu.rate_hz: expected a number, got nothing");
  }
  SECTION("not finite") {
    const InputError e = parseError(replaceLine(minimalConfig(), 2, "  rate_hz: nan"));
    CHECK_THAT(e.what(), Contains("imu.rate_hz: expected a finite number"));
  }
  SECTION("a number for a section") {
    const InputError e = parseError(replaceLine(minimalConfig(), 2, "wheels: 5"));
    CHECK(std::string(e.what()) == "test.yaml:2: wheels: expected a section (a map of keys), got '5'");
  }
  SECTION("a bad element of a list of lists names its index and line") {
    const InputError e = parseError(replaceLine(minimalConfig(), 13, "    - [1, x, 0, -0.2]"));
    CHECK(std::string(e.what()) == "test.yaml:13: camera.T_cam_imu[2][1]: expected a number, got 'x'");
  }
  SECTION("a list of the wrong length") {
    const InputError e = parseError(replaceLine(minimalConfig(), 7, "  intrinsics: [400, 410, 320]"));
    CHECK(std::string(e.what()) == "test.yaml:7: camera.intrinsics: expected a list of 4 numbers, got 3 values");
  }
}

TEST_CASE("config: values out of range are errors naming the range", "[config]") {
  SECTION("negative rate") {
    const InputError e = parseError(replaceLine(minimalConfig(), 2, "  rate_hz: -5"));
    CHECK(std::string(e.what()) == "test.yaml:2: imu.rate_hz: expected a positive number, got -5");
  }
  SECTION("zero rate") {
    const InputError e = parseError(replaceLine(minimalConfig(), 2, "  rate_hz: 0"));
    CHECK_THAT(e.what(), Contains("expected a positive number, got 0"));
  }
  SECTION("gravity with a misplaced decimal point") {
    const InputError e = parseError(insertAfter(minimalConfig(), 2, "  gravity_magnitude: 98.1"));
    CHECK(std::string(e.what()) == "test.yaml:3: imu.gravity_magnitude: expected a number in [9.7, 9.9], got 98.1");
  }
  SECTION("one element of a vector") {
    const InputError e = parseError(insertAfter(minimalConfig(), 4, "  xi_prior_sigma: [0.1, 0.1, 0, 0.1, 0.1]"));
    CHECK(std::string(e.what()) ==
          "test.yaml:5: kinematics.xi_prior_sigma[2]: expected a positive number, got 0");
  }
  SECTION("resolution that is not whole pixels") {
    const InputError e = parseError(replaceLine(minimalConfig(), 9, "  resolution: [640.5, 480]"));
    CHECK(e.line() == 9);
    CHECK_THAT(e.what(), Contains("camera.resolution: expected [width, height] as positive whole numbers"));
  }
  SECTION("principal point outside the image (camera_model's check, at the intrinsics line)") {
    const InputError e = parseError(replaceLine(minimalConfig(), 7, "  intrinsics: [400, 410, 700, 240]"));
    CHECK(e.line() == 7);
    CHECK_THAT(e.what(), Contains("camera.intrinsics: camera principal point cx = 700"));
  }
}

TEST_CASE("config: an unknown enum name lists the valid names, aliases are accepted", "[config]") {
  const InputError e = parseError(replaceLine(minimalConfig(), 6, "  distortion_model: fisheye"));
  CHECK(std::string(e.what()) ==
        "test.yaml:6: camera.distortion_model: unknown value 'fisheye' (valid: radtan, equidistant, equi)");

  const SkidvioConfig equi = parseConfig(replaceLine(minimalConfig(), 6, "  distortion_model: equi"), "test.yaml");
  CHECK(equi.robot.camera.intrinsics.distortion == DistortionModel::kEquidistant);

  const InputError policy = parseError(minimalConfig() + "dataset:\n  timestamp_policy: ignore\n");
  CHECK(policy.line() == 21);
  CHECK_THAT(policy.what(), Contains("dataset.timestamp_policy: unknown value 'ignore' (valid: drop, error)"));
  const SkidvioConfig strict = parseConfig(minimalConfig() + "dataset:\n  timestamp_policy: error\n", "test.yaml");
  CHECK(strict.dataset.timestamp_policy == TimestampPolicy::kError);
}

TEST_CASE("config: a missing required key is named with its path", "[config]") {
  SECTION("inside a present section: at the section's line") {
    const InputError e = parseError(replaceLine(minimalConfig(), 7, "  pixel_noise_sigma: 1.0"));
    CHECK(std::string(e.what()) == "test.yaml:5: missing required key 'camera.intrinsics'");
  }
  SECTION("with a likely typo of it in the section") {
    const InputError e = parseError(replaceLine(minimalConfig(), 4, "  trackwidth: 0.4"));
    CHECK(std::string(e.what()) == "test.yaml:3: missing required key 'kinematics.track_width' (is "
                                   "'kinematics.trackwidth' on line 4 a typo of it?)");
  }
  SECTION("at top level") {
    std::string text = minimalConfig();
    text = text.substr(0, text.find("T_I_O:"));
    const InputError e = parseError(text);
    CHECK(std::string(e.what()) == "test.yaml: missing required key 'T_I_O'");
  }
  SECTION("in a section that only an override gives: about the file, not the override") {
    std::string text = minimalConfig();
    text = text.substr(0, text.find("camera:")) + text.substr(text.find("T_I_O:"));
    const InputError e = parseError(text, {"camera.rate_hz=20"});
    CHECK(std::string(e.what()) == "test.yaml: missing required key 'camera.distortion_model'");
  }
  SECTION("a whole section missing") {
    const InputError e = parseError("imu:\n  rate_hz: 200\n");
    CHECK(std::string(e.what()) == "test.yaml: missing required key 'kinematics.track_width'");
  }
}

TEST_CASE("config: a transform that is not rigid is rejected", "[config]") {
  SECTION("scaled rotation") {
    const InputError e = parseError(replaceLine(minimalConfig(), 11, "    - [0, -2, 0, 0]"));
    CHECK(e.line() == 10);
    CHECK_THAT(e.what(), Contains("camera.T_cam_imu: expected a rigid transform"));
    CHECK_THAT(e.what(), Contains("not orthonormal"));
  }
  SECTION("reflection") {
    const InputError e = parseError(replaceLine(minimalConfig(), 11, "    - [0, 1, 0, 0]"));
    CHECK_THAT(e.what(), Contains("determinant -1 (a reflection)"));
  }
  SECTION("last row") {
    const InputError e = parseError(replaceLine(minimalConfig(), 19, "  - [0, 0, 0.5, 1]"));
    CHECK(e.line() == 15);
    CHECK_THAT(e.what(), Contains("T_I_O: expected a rigid transform"));
    CHECK_THAT(e.what(), Contains("the last row"));
  }
  SECTION("3 rows") {
    const InputError e = parseError(replaceLine(minimalConfig(), 19, ""));
    CHECK_THAT(e.what(), Contains("T_I_O: expected a list of 4 rows, each a list of 4 numbers, got 3 rows"));
  }
}

TEST_CASE("config: rounded rotations are accepted and made exactly orthonormal", "[config]") {
  // 45 degrees about z, written with 4 decimals.
  YAML::Node doc = YAML::Load(
      "T: [[0.7071, -0.7071, 0, 1], [0.7071, 0.7071, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]\n");
  ConfigReader reader(doc, "t.yaml");
  Pose T;
  REQUIRE(reader.readRigidTransform("T", T));
  reader.finish();
  CHECK((T.R.transpose() * T.R - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-14);
  CHECK(T.R.determinant() == Approx(1.0));
  CHECK(T.R(0, 0) == Approx(std::sqrt(0.5)).epsilon(1e-12));
  CHECK(T.R(1, 0) == Approx(std::sqrt(0.5)).epsilon(1e-12));
  CHECK(T.p == Vec3(1, 2, 3));
}

TEST_CASE("config: a bad xi prior is rejected at its line", "[config]") {
  SECTION("Y_l below Y_r") {
    const InputError e = parseError(insertAfter(minimalConfig(), 4, "  xi_prior: [0, -0.2, 0.2, 1, 1]"));
    CHECK(e.line() == 5);
    CHECK_THAT(e.what(), Contains("kinematics.xi_prior: kinematic parameters: Y_l - Y_r = -0.4 m"));
  }
  SECTION("non-positive alpha") {
    const InputError e = parseError(insertAfter(minimalConfig(), 4, "  xi_prior: [0, 0.3, -0.3, 0, 1]"));
    CHECK_THAT(e.what(), Contains("alpha_l = 0"));
  }
  SECTION("absent prior, track too narrow for the derived differential-drive xi") {
    const InputError e = parseError(replaceLine(minimalConfig(), 4, "  track_width: 0.01"));
    CHECK(e.line() == 4);
    CHECK_THAT(e.what(), Contains("kinematics.track_width: kinematic parameters"));
  }
}

TEST_CASE("config: overrides set nested keys, unknown ones fail like typos", "[config]") {
  SECTION("nested numeric key, replacing the file's value") {
    const SkidvioConfig c = parseConfig(minimalConfig(), "test.yaml", {"imu.rate_hz=400"});
    CHECK(c.robot.imu.rate_hz == 400.0);
  }
  SECTION("a key absent from the file, a list value, an enum") {
    const SkidvioConfig c = parseConfig(minimalConfig(), "test.yaml",
                                        {"wheels.rate_hz=50", "kinematics.xi_prior=[0.01, 0.3, -0.3, 0.9, 0.95]",
                                         "dataset.timestamp_policy=error"});
    CHECK(c.robot.wheels.rate_hz == 50.0);
    CHECK(c.robot.kinematics.xi_prior(XiIndex::alpha_r) == 0.95);
    CHECK(c.dataset.timestamp_policy == TimestampPolicy::kError);
  }
  SECTION("later overrides win") {
    const SkidvioConfig c = parseConfig(minimalConfig(), "test.yaml", {"imu.rate_hz=400", "imu.rate_hz=300"});
    CHECK(c.robot.imu.rate_hz == 300.0);
  }
  SECTION("an unknown nested key") {
    const InputError e = parseError(minimalConfig(), {"imu.rate_hx=400"});
    CHECK(e.line() == 0);
    CHECK_THAT(e.what(), StartsWith("test.yaml: override 'imu.rate_hx=400': unknown key 'imu.rate_hx'"));
    CHECK_THAT(e.what(), Contains("did you mean 'imu.rate_hz'?"));
  }
  SECTION("a section no module reads") {
    const InputError e = parseError(minimalConfig(), {"filter.max_clones=15"});
    CHECK_THAT(e.what(), StartsWith("test.yaml: override 'filter.max_clones=15': unknown key 'filter'"));
  }
  SECTION("a bad value names the override") {
    const InputError e = parseError(minimalConfig(), {"imu.rate_hz=fast"});
    CHECK(std::string(e.what()) ==
          "test.yaml: override 'imu.rate_hz=fast': imu.rate_hz: expected a number, got 'fast'");
  }
  SECTION("malformed overrides") {
    CHECK_THAT(parseError(minimalConfig(), {"imu.rate_hz"}).what(), Contains("expected key.path=value"));
    CHECK_THAT(parseError(minimalConfig(), {"imu.rate_hz="}).what(), Contains("the value is empty"));
    CHECK_THAT(parseError(minimalConfig(), {"imu..rate_hz=3"}).what(), Contains("empty name"));
    CHECK_THAT(parseError(minimalConfig(), {"imu.rate_hz.x=3"}).what(),
               Contains("'imu.rate_hz' is not a section"));
  }
}

TEST_CASE("config: applyOverride creates sections and leaves the rest of the tree alone", "[config]") {
  YAML::Node root = YAML::Load("a:\n  b: 1\n  c: 2\n");
  const ConfigOverride o = applyOverride(root, "x.y.z=7");
  CHECK(o.key_path == "x.y.z");
  CHECK(o.created_path == "x");
  CHECK(root["x"]["y"]["z"].as<int>() == 7);
  const ConfigOverride o2 = applyOverride(root, "a.b = 5");
  CHECK(o2.created_path == "a.b");
  CHECK(root["a"]["b"].as<int>() == 5);
  CHECK(root["a"]["c"].as<int>() == 2);
  CHECK(root.size() == 2);
}

TEST_CASE("config: a YAML syntax error names its line", "[config]") {
  const InputError e = parseError(replaceLine(minimalConfig(), 7, "  intrinsics: [400, 410, 320, 240"));
  CHECK(e.file() == "test.yaml");
  CHECK(e.line() >= 7);
  CHECK_THAT(e.what(), Contains("YAML syntax error"));
}

TEST_CASE("config: reader reads scalars strictly and keeps defaults for absent keys", "[config]") {
  YAML::Node doc = YAML::Load("n: 3\nflag: yes\nname: abc\nlist: [1, 2.5]\nsec:\n  x: 1.5\n");
  ConfigReader reader(doc, "t.yaml");
  int n = 0;
  bool flag = false;
  std::string name;
  std::vector<double> list;
  double absent = 42.0;
  CHECK(reader.read("n", n));
  CHECK(reader.read("flag", flag));
  CHECK(reader.read("name", name));
  CHECK(reader.read("list", list));
  CHECK_FALSE(reader.read("absent", absent));
  CHECK(n == 3);
  CHECK(flag);
  CHECK(name == "abc");
  CHECK(list == std::vector<double>{1.0, 2.5});
  CHECK(absent == 42.0);
  // sec not opened yet: unknown, as a whole.
  REQUIRE(reader.unknownKeyProblems().size() == 1);
  CHECK(reader.unknownKeyProblems()[0] == "t.yaml:5: unknown key 'sec' (valid: n, flag, name, list, absent)");
  ConfigReader sec = reader.child("sec");
  // Opened but sec.x not read: unknown, listing what sec takes.
  REQUIRE(reader.unknownKeyProblems().size() == 1);
  CHECK(reader.unknownKeyProblems()[0] == "t.yaml:6: unknown key 'sec.x' (valid in 'sec': none)");
  double x = 0.0;
  CHECK(sec.read("x", x));
  CHECK(x == 1.5);
  CHECK_NOTHROW(reader.finish());

  YAML::Node bad = YAML::Load("n: 1.5\nm: 010\nb: maybe\n");
  ConfigReader bad_reader(bad, "t.yaml");
  CHECK_THROWS_WITH(bad_reader.read("n", n), "t.yaml:1: n: expected an integer, got '1.5'");
  CHECK(bad_reader.read("m", n));
  CHECK(n == 10);  // decimal, not octal
  CHECK_THROWS_WITH(bad_reader.read("b", flag), "t.yaml:3: b: expected true or false, got 'maybe'");
}

TEST_CASE("config: formatNumber writes the shortest text that reads back exactly", "[config]") {
  CHECK(ConfigWriter::formatNumber(200.0) == "200");
  CHECK(ConfigWriter::formatNumber(-0.0) == "0");
  CHECK(ConfigWriter::formatNumber(0.1) == "0.1");
  CHECK(ConfigWriter::formatNumber(1.2217e-4) == "0.00012217");
  CHECK(ConfigWriter::formatNumber(2e-5) == "2e-05");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-12, 12);
  for (int i = 0; i < 2000; ++i) {
    const double v = mantissa(rng) * std::pow(10.0, exponent(rng));
    double back = 0.0;
    REQUIRE(YAML::convert<double>::decode(YAML::Load(ConfigWriter::formatNumber(v)), back));
    REQUIRE(back == v);
  }
}

TEST_CASE("config: ConfigWriter output is YAML the reader accepts", "[config]") {
  ConfigWriter out;
  out.comment("header");
  out.write("d", 0.1, "m");
  out.write("i", 3);
  out.write("b", true);
  out.write("s", "true");  // a string that looks like a bool is quoted
  out.write("t", "radtan");
  out.beginSection("sec", "a section");
  out.write("v", Vec3(1.0, -2.5, 1e-9), "m");
  out.endSection();
  const std::string text = out.str();
  CHECK_THAT(text, Contains("# header"));
  CHECK_THAT(text, Contains("d: 0.1  # m"));
  CHECK_THAT(text, Contains("s: \"true\""));
  CHECK_THAT(text, Contains("v: [1, -2.5, 1e-09]  # m"));

  ConfigReader in(YAML::Load(text), "w.yaml");
  double d = 0;
  int i = 0;
  bool b = false;
  std::string s, t;
  Vec3 v = Vec3::Zero();
  in.require("d", d);
  in.require("i", i);
  in.require("b", b);
  in.require("s", s);
  in.require("t", t);
  ConfigReader sec = in.child("sec");
  sec.require("v", v);
  CHECK_NOTHROW(in.finish());
  CHECK(d == 0.1);
  CHECK(i == 3);
  CHECK(b);
  CHECK(s == "true");
  CHECK(t == "radtan");
  CHECK(v == Vec3(1.0, -2.5, 1e-9));
}
