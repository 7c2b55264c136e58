// Tests of the skidvio executable itself (issue 8): every case runs the built
// binary (SKIDVIO_EXECUTABLE, from CMake) through the shell in its own
// temporary folder and checks the exit code, the files and the messages.
#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/skidvio_process.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;
using skidvio::test::TempDir;
using skidvio::test::runSkidvio;
using Result = skidvio::test::SkidvioResult;

namespace {

/// The lines of a text file.
std::vector<std::string> readLines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

void writeLines(const fs::path& file, const std::vector<std::string>& lines) {
  std::ofstream out(file);
  for (const std::string& line : lines) out << line << "\n";
}

/// `simulate --scenario short --seed 1 --out DIR/data`: 60 s of data, well under a second.
fs::path simulateShort(const TempDir& dir) {
  const Result sim = runSkidvio("simulate --scenario short --seed 1 --out data", dir.path());
  INFO(sim.output);
  REQUIRE(sim.exit_code == 0);
  return dir.path() / "data";
}

}  // namespace

TEST_CASE("cli: --help and --version exit 0", "[cli]") {
  const TempDir dir;
  const Result help = runSkidvio("--help", dir.path());
  CHECK(help.exit_code == 0);
  for (const char* command : {"simulate", "run", "eval", "check-dataset", "check-config", "compare"}) {
    CHECK_THAT(help.output, Catch::Contains(command));
  }
  const Result version = runSkidvio("--version", dir.path());
  CHECK(version.exit_code == 0);
  CHECK_THAT(version.output, Catch::StartsWith("skidvio 0."));
  const Result run_help = runSkidvio("run --help", dir.path());
  CHECK(run_help.exit_code == 0);
  CHECK_THAT(run_help.output, Catch::Contains("--imu-rate") && Catch::Contains("trajectory_imu.tum"));
  // No subcommand is a usage error, not a crash.
  CHECK(runSkidvio("", dir.path()).exit_code != 0);
}

TEST_CASE("cli: simulate, run and eval a short run", "[cli]") {
  const TempDir dir;
  const fs::path data = simulateShort(dir);
  CHECK(fs::is_regular_file(data / "imu0" / "data.csv"));
  CHECK(fs::is_regular_file(data / "config.yaml"));

  const Result run = runSkidvio("run --dataset data --out R --quiet", dir.path());
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("outputs in R/"));
  CHECK_THAT(run.output, !Catch::Contains("# skidvio run report"));  // --quiet: no report on the terminal
  for (const char* file :
       {"trajectory.tum", "xi.csv", "pose_cov.csv", "timing.csv", "config_used.yaml", "report.json", "report.md"}) {
    INFO(file);
    CHECK(fs::file_size(dir.path() / "R" / file) > 0);
  }
  CHECK_FALSE(fs::exists(dir.path() / "R" / "trajectory_imu.tum"));  // only with --imu-rate
  const std::string json = dir.read("R/report.json");
  CHECK_THAT(json, Catch::Contains("\"ate\""));
  CHECK_THAT(json, Catch::Contains("\"rmse\""));
  const std::string report = dir.read("R/report.md");
  CHECK_THAT(report, Catch::Contains("ATE (pos-yaw aligned)"));
  // The built-in robot's camera: 0.10 m over the IMU, the IMU 0.20 m over O.
  CHECK_THAT(report, Catch::Contains("| ground rows | on: the camera is 0.300 m above the ground plane"));
  CHECK_THAT(report, !Catch::Contains("the ground was estimated"));
  // With the ground offset estimated the row gives its estimate.
  const Result offset = runSkidvio(
      "run --dataset data --out R_offset --quiet --set filter.msckf.ground_features.estimate_offset=true", dir.path());
  INFO(offset.output);
  REQUIRE(offset.exit_code == 0);
  CHECK_THAT(dir.read("R_offset/report.md"),
             Catch::Matches("[\\s\\S]*\\| ground rows \\| on: the camera is 0\\.300 m above [^|]*; the ground was "
                            "estimated -?[0-9.]+ cm from that plane \\(sigma [0-9.]+ cm, at the end\\)[\\s\\S]*"));
  const std::size_t keyframes = readLines(dir.path() / "R" / "trajectory.tum").size();
  CHECK(keyframes > 50);

  const Result eval = runSkidvio("eval --est R/trajectory.tum --dataset data", dir.path());
  INFO(eval.output);
  CHECK(eval.exit_code == 0);
  CHECK_THAT(eval.output, Catch::Contains("ATE"));

  SECTION("run --config config_used.yaml repeats the run") {
    const Result again = runSkidvio("run --dataset data --config R/config_used.yaml --out R2 --quiet", dir.path());
    INFO(again.output);
    REQUIRE(again.exit_code == 0);
    CHECK(dir.read("R2/trajectory.tum") == dir.read("R/trajectory.tum"));
  }
  SECTION("a second run into the same folder needs --force, which replaces the earlier run") {
    const Result refused = runSkidvio("run --dataset data --out R --quiet --profile low-cpu", dir.path());
    INFO(refused.output);
    CHECK(refused.exit_code == 2);
    CHECK_THAT(refused.output, Catch::Contains("R: output folder exists and is not empty (use --force"));
    CHECK(readLines(dir.path() / "R" / "trajectory.tum").size() == keyframes);  // untouched
    const Result forced = runSkidvio("run --dataset data --out R --quiet --profile low-cpu --force", dir.path());
    INFO(forced.output);
    REQUIRE(forced.exit_code == 0);
    CHECK(readLines(dir.path() / "R" / "trajectory.tum").size() < keyframes);  // low-cpu: fewer keyframes
    CHECK_THAT(dir.read("R/config_used.yaml"), Catch::Contains("klt_window_px: 11"));
  }
  SECTION("--imu-rate adds trajectory_imu.tum at IMU rate; eval reads it") {
    const Result rated = runSkidvio("run --dataset data --out RI --quiet --imu-rate", dir.path());
    INFO(rated.output);
    REQUIRE(rated.exit_code == 0);
    CHECK(dir.read("RI/trajectory.tum") == dir.read("R/trajectory.tum"));
    const std::size_t lines = readLines(dir.path() / "RI" / "trajectory_imu.tum").size();
    CHECK(lines > 10 * keyframes);
    const Result eval_rated = runSkidvio("eval --est RI/trajectory_imu.tum --dataset data", dir.path());
    INFO(eval_rated.output);
    CHECK(eval_rated.exit_code == 0);
    CHECK_THAT(eval_rated.output, Catch::Contains("ATE"));
  }
  SECTION("without --out the outputs go to runs/<dataset name>, also for 'data/'") {
    const Result r = runSkidvio("run --dataset data/ --quiet", dir.path());
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(dir.read("runs/data/trajectory.tum") == dir.read("R/trajectory.tum"));
  }
  SECTION("without --quiet the report goes to the terminal too") {
    const Result loud = runSkidvio("run --dataset data --out R3", dir.path());
    REQUIRE(loud.exit_code == 0);
    CHECK_THAT(loud.output, Catch::Contains("# skidvio run report"));
  }
}

TEST_CASE("cli: time jumps and repeated or out-of-order samples are survived and reported", "[cli]") {
  const TempDir dir;
  const fs::path data = simulateShort(dir);
  // imu0/data.csv: a header line, then 200 Hz rows. Remove 1 s of rows from
  // 20 s on (a time jump of the IMU clock), repeat a row (a duplicated
  // stamp) and put a row from 10 s back after 40 s (the clock jumping back).
  std::vector<std::string> lines = readLines(data / "imu0" / "data.csv");
  REQUIRE(lines.size() > 10000);
  std::vector<std::string> edited(lines.begin(), lines.begin() + 1 + 20 * 200);
  edited.insert(edited.end(), lines.begin() + 1 + 21 * 200, lines.begin() + 1 + 40 * 200);
  edited.push_back(lines[1 + 40 * 200 - 1]);  // duplicated
  edited.push_back(lines[1 + 30 * 200]);      // out of order
  edited.insert(edited.end(), lines.begin() + 1 + 40 * 200, lines.end());
  writeLines(data / "imu0" / "data.csv", edited);
  // wheel0/data.csv (100 Hz): 1 s without wheel samples from 45 s on.
  lines = readLines(data / "wheel0" / "data.csv");
  edited.assign(lines.begin(), lines.begin() + 1 + 45 * 100);
  edited.insert(edited.end(), lines.begin() + 1 + 46 * 100, lines.end());
  writeLines(data / "wheel0" / "data.csv", edited);

  const Result check = runSkidvio("check-dataset data", dir.path());
  INFO(check.output);
  CHECK(check.exit_code == 0);
  CHECK_THAT(check.output, Catch::Contains("dropped 2 (duplicated 1, out of order 1"));

  const Result run = runSkidvio("run --dataset data --out R --quiet", dir.path());
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const std::string report = dir.read("R/report.md");
  INFO(report);
  CHECK_THAT(report, Catch::Contains("| dropped by the readers (dup./out of order/jumped ahead) | 2 IMU, 0 wheel"));
  // The IMU gap is bridged (at each keyframe inside it) and counted; the
  // odometry interval over the wheel gap is skipped.
  CHECK_THAT(report, Catch::Contains("s: IMU gap of") && Catch::Contains("s bridged"));
  CHECK_THAT(report, !Catch::Contains("| faults | 0 IMU gaps"));
  CHECK_THAT(report, Catch::Contains("s: odometry constraint skipped: wheel-sample gap"));
  CHECK_THAT(report, !Catch::Contains(" 0 skipped for wheel gaps"));
  // It ran to the end of the data.
  const std::vector<std::string> trajectory = readLines(dir.path() / "R" / "trajectory.tum");
  REQUIRE_FALSE(trajectory.empty());
  CHECK(std::stod(trajectory.back()) > 59.0);
}

TEST_CASE("cli: montecarlo refuses a bad --xi-init-offset before simulating", "[cli]") {
  const TempDir dir;
  const Result r = runSkidvio(
      "montecarlo --scenario short --seeds 1 --jobs 1 --xi-init-offset 0.08,0.14,-0.1,0.2 --out M", dir.path());
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("skidvio: error: --xi-init-offset: expected 5 comma-separated numbers, "
                                       "got '0.08,0.14,-0.1,0.2'"));
  CHECK_FALSE(fs::exists(dir.path() / "M"));
}

TEST_CASE("cli: bad input exits non-zero with a message naming the file and line", "[cli]") {
  const TempDir dir;
  const fs::path data = simulateShort(dir);

  SECTION("a config with an unknown key") {
    std::vector<std::string> lines = readLines(data / "config.yaml");
    lines.push_back("wheel_radius_typo: 0.1");
    writeLines(dir.path() / "bad.yaml", lines);
    const std::string line = std::to_string(lines.size());
    for (const std::string& command : {std::string("run --dataset data --config bad.yaml --out R --quiet"),
                                       std::string("check-config bad.yaml")}) {
      const Result r = runSkidvio(command, dir.path());
      INFO(command << "\n" << r.output);
      CHECK(r.exit_code != 0);
      CHECK_THAT(r.output, Catch::Contains("bad.yaml:" + line + ":") && Catch::Contains("wheel_radius_typo"));
    }
  }
  SECTION("a folder given as the config, a negative seed, an unknown profile") {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"check-config data", "data: is a folder, expected the config file"},
        {"run --dataset data --config data/imu0 --out R --quiet", "data/imu0: is a folder, expected the config file"},
        {"simulate --scenario short --seed -1 --out S", "--seed: expected a non-negative integer, got '-1'"},
        {"montecarlo --scenario short --seeds 1 --first-seed -2 --out M", "expected a non-negative integer, got '-2'"},
        {"run --dataset data --out R --quiet --profile fast", "unknown profile 'fast' (valid: default, low-cpu)"}};
    for (const auto& [command, message] : cases) {
      const Result r = runSkidvio(command, dir.path());
      INFO(command << "\n" << r.output);
      CHECK(r.exit_code != 0);
      CHECK_THAT(r.output, Catch::Contains(message));
    }
    CHECK_FALSE(fs::exists(dir.path() / "S"));
  }
  SECTION("eval of an estimate of two poses says the drift percentage means nothing") {
    writeLines(dir.path() / "two.tum", {"0.0 0 0 0 0 0 0 1", "0.1 0 0 0 0 0 0 1"});
    const Result r = runSkidvio("eval --est two.tum --dataset data", dir.path());
    INFO(r.output);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.output, Catch::Contains("the drift percentage and the RPE are not meaningful"));
  }
  SECTION("check-config accepts the dataset's config and prints the effective one") {
    const Result r = runSkidvio("check-config data/config.yaml", dir.path());
    INFO(r.output);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.output, Catch::Contains("filter:"));
  }
  SECTION("--set with an unknown key names the key") {
    for (const std::string& command : {std::string("run --dataset data --out R --quiet --set filter.no_such_key=3"),
                                       std::string("check-config data/config.yaml --set filter.no_such_key=3")}) {
      const Result r = runSkidvio(command, dir.path());
      INFO(command << "\n" << r.output);
      CHECK(r.exit_code != 0);
      CHECK_THAT(r.output, Catch::Contains("filter.no_such_key"));
    }
  }
  SECTION("a dataset folder that does not exist") {
    for (const std::string& command :
         {std::string("run --dataset no_such_folder --out R --quiet"), std::string("check-dataset no_such_folder"),
          std::string("run --dataset no_such_folder --config data/config.yaml --out R --quiet")}) {
      const Result r = runSkidvio(command, dir.path());
      INFO(command << "\n" << r.output);
      CHECK(r.exit_code != 0);
      CHECK_THAT(r.output, Catch::Contains("no_such_folder"));
    }
    CHECK_FALSE(fs::exists(dir.path() / "R"));
  }
  SECTION("text in a number on line 5 of imu0/data.csv") {
    std::vector<std::string> lines = readLines(data / "imu0" / "data.csv");
    REQUIRE(lines.size() > 5);
    const std::size_t comma = lines[4].find(',');
    REQUIRE(comma != std::string::npos);
    lines[4] = lines[4].substr(0, comma) + ",0.0x1" + lines[4].substr(lines[4].find(',', comma + 1));
    writeLines(data / "imu0" / "data.csv", lines);
    for (const std::string& command :
         {std::string("run --dataset data --out R --quiet"), std::string("check-dataset data")}) {
      const Result r = runSkidvio(command, dir.path());
      INFO(command << "\n" << r.output);
      CHECK(r.exit_code != 0);
      CHECK_THAT(r.output, Catch::Contains("imu0/data.csv:5:") && Catch::Contains("0.0x1"));
    }
  }
  SECTION("NaN in imu0/data.csv is malformed input (docs/dataset_format.md), named by file and line") {
    std::vector<std::string> lines = readLines(data / "imu0" / "data.csv");
    const std::size_t comma = lines[100].find(',');
    lines[100] = lines[100].substr(0, comma) + ",nan" + lines[100].substr(lines[100].find(',', comma + 1));
    writeLines(data / "imu0" / "data.csv", lines);
    const Result r = runSkidvio("run --dataset data --out R --quiet", dir.path());
    INFO(r.output);
    CHECK(r.exit_code != 0);
    CHECK_THAT(r.output, Catch::Contains("imu0/data.csv:101:"));
  }
  SECTION("check-dataset on a good dataset") {
    const Result r = runSkidvio("check-dataset data", dir.path());
    INFO(r.output);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.output, Catch::Contains("usable"));
  }
  SECTION("check-dataset --images decodes the listed images: truncated and wrong-sized ones are found") {
    cv::Mat grey(400, 640, CV_8UC1, cv::Scalar(90));
    cv::circle(grey, cv::Point(320, 200), 80, cv::Scalar(200), -1);
    fs::create_directories(data / "cam0" / "data");
    REQUIRE(cv::imwrite((data / "cam0" / "data" / "good.png").string(), grey));
    REQUIRE(cv::imwrite((data / "cam0" / "data" / "small.png").string(), grey(cv::Rect(0, 0, 320, 200))));
    const std::string png = dir.read("data/cam0/data/good.png");
    dir.write("data/cam0/data/cut.png", png.substr(0, png.size() / 2));
    writeLines(data / "cam0" / "data.csv",
               {"#timestamp [ns],filename", "1000000000,good.png", "1100000000,cut.png", "1200000000,small.png"});
    const Result listed = runSkidvio("check-dataset data", dir.path());
    INFO(listed.output);
    CHECK(listed.exit_code == 0);
    CHECK_THAT(listed.output, !Catch::Contains("do not load"));  // without --images the files are only listed
    const Result decoded = runSkidvio("check-dataset data --images", dir.path());
    INFO(decoded.output);
    CHECK(decoded.exit_code == 0);
    CHECK_THAT(decoded.output, Catch::Contains("2 listed images do not load") && Catch::Contains("cut.png: truncated PNG"));
    const Result strict = runSkidvio("check-dataset data --images --strict", dir.path());
    CHECK(strict.exit_code == 2);
    fs::remove(data / "cam0" / "data" / "cut.png");
    const Result sized = runSkidvio("check-dataset data --images", dir.path());
    INFO(sized.output);
    CHECK_THAT(sized.output, Catch::Contains("small.png: 320x200 px, expected 640x400"));
  }
  SECTION("an unknown option is a usage error") {
    const Result r = runSkidvio("run --dataset data --no-such-option", dir.path());
    CHECK(r.exit_code != 0);
    CHECK_THAT(r.output, Catch::Contains("--no-such-option"));
  }
}

TEST_CASE("cli: doctor on a simulated dataset, and with a turned IMU in T_I_O", "[cli][doctor]") {
  const TempDir dir;
  const fs::path data = simulateShort(dir);
  const Result ok = runSkidvio("doctor data --json doctor.json --patch-out patch.yaml", dir.path());
  INFO(ok.output);
  CHECK(ok.exit_code == 0);
  CHECK_THAT(ok.output, Catch::Contains("[ok]   imu0 rate: 200.0 Hz") &&
                            Catch::Contains("[ok]   gravity direction: at rest") &&
                            Catch::Contains("[ok]   wheel stream smoothing") && Catch::Contains("camera tracks") &&
                            Catch::Contains("verdict: "));
  CHECK(fs::exists(dir.path() / "doctor.json"));
  CHECK_THAT(readLines(dir.path() / "doctor.json")[0], Catch::StartsWith("{"));
  CHECK_THAT(readLines(dir.path() / "patch.yaml")[0], Catch::StartsWith("# skidvio doctor"));

  // The same robot with a config claiming the IMU is turned (x forward -> z up).
  std::vector<std::string> config = readLines(data / "config.yaml");
  for (std::size_t i = 0; i + 3 < config.size(); ++i) {
    if (config[i].rfind("T_I_O:", 0) != 0) continue;
    config[i + 1] = "  - [0, 0, 1, 0]";
    config[i + 2] = "  - [0, 1, 0, 0]";
    config[i + 3] = "  - [-1, 0, 0, -0.2]";
  }
  writeLines(dir.path() / "turned.yaml", config);
  const Result turned = runSkidvio("doctor data --config turned.yaml", dir.path());
  INFO(turned.output);
  CHECK(turned.exit_code == 1);
  CHECK_THAT(turned.output, Catch::Contains("[fail] gravity direction") &&
                                Catch::Contains("the IMU rotation in T_I_O is probably wrong") &&
                                Catch::Contains("suggested axis-aligned T_I_O rotation R_I_O = [1 0 0; 0 1 0; 0 0 1]"));

  const Result missing = runSkidvio("doctor no_such_dataset", dir.path());
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.output, Catch::Contains("no_such_dataset"));
}

TEST_CASE("cli: a run that produces no keyframe exits 1 and says why", "[cli]") {
  const TempDir dir;
  const fs::path data = simulateShort(dir);
  // Five IMU rows: the estimator can never initialize.
  std::vector<std::string> imu = readLines(data / "imu0" / "data.csv");
  imu.resize(6);
  writeLines(data / "imu0" / "data.csv", imu);
  const Result r = runSkidvio("run --dataset data --out R --quiet", dir.path());
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("no keyframe") && Catch::Contains("5 IMU"));
}

TEST_CASE("cli: an accelerometer without gravity is refused by check-dataset and by run", "[cli]") {
  const TempDir dir;
  const fs::path data = simulateShort(dir);
  // Every accelerometer reading zeroed (a dead sensor), gyro kept.
  std::vector<std::string> imu = readLines(data / "imu0" / "data.csv");
  for (std::size_t i = 1; i < imu.size(); ++i) {
    std::string& row = imu[i];
    std::size_t comma = 0;
    for (int k = 0; k < 4; ++k) comma = row.find(',', comma + 1);
    row = row.substr(0, comma) + ",0,0,0";
  }
  writeLines(data / "imu0" / "data.csv", imu);
  const Result check = runSkidvio("check-dataset data", dir.path());
  INFO(check.output);
  CHECK(check.exit_code == 2);
  CHECK_THAT(check.output, Catch::Contains("imu0/data.csv") && Catch::Contains("not gravity"));
  const Result run = runSkidvio("run --dataset data --out R --quiet", dir.path());
  INFO(run.output);
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains("no keyframe") && Catch::Contains("not gravity"));
}
