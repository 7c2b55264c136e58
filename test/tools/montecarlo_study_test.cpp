#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <sstream>

#include "core/config_reader.h"
#include "core/error.h"
#include "core/xi_file.h"
#include "support/temp_dir.h"
#include "tools/run/montecarlo_study.h"

using namespace skidvio;

namespace {

MonteCarloOptions shortStudy(const test::TempDir& dir) {
  MonteCarloOptions o;
  o.scenario = "short";
  o.seeds = 2;
  o.first_seed = 7;
  o.variants = {"xi"};
  o.robot_config = std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml";
  o.out = dir.path() / "study";
  o.jobs = 2;
  return o;
}

}  // namespace

TEST_CASE("a tiny Monte-Carlo study: 2 seeds of short, 1 variant, a CSV row each with finite numbers",
          "[study][montecarlo]") {
  const test::TempDir dir;
  MonteCarloOptions o = shortStudy(dir);
  const Vec5 offset = (Vec5() << 0.08, 0.14, -0.10, 0.2, 0.2).finished();  // the paper's bad start
  o.xi_init_offset = offset;
  int progress_calls = 0;
  const MonteCarloStudy study = runMonteCarloStudy(o, [&](const MonteCarloProgress& p) {
    ++progress_calls;
    CHECK(p.seeds == 2);
    CHECK(p.error.empty());
  });
  CHECK(progress_calls == 4);  // simulate + run, per seed
  REQUIRE(study.failed() == 0);
  REQUIRE(study.runs.size() == 2);
  CHECK(study.runs[0].seed == 7);
  CHECK(study.runs[1].seed == 8);

  std::stringstream csv(dir.read("study/montecarlo.csv"));
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(csv, line);) {
    std::vector<std::string> fields;
    std::stringstream l(line);
    for (std::string f; std::getline(l, f, ',');) fields.push_back(f);
    rows.push_back(fields);
  }
  REQUIRE(rows.size() == 3);  // header + 2 runs
  for (const char* column : {"drift_norm_m", "ate_se3_rmse_m", "ate_posyaw_rmse_m", "roll_rmse_deg",
                             "pitch_rmse_deg", "nees_position", "nees_orientation", "xi_rmse_X_v_m", "cpu_s"}) {
    const std::size_t c = 4 + studyMetricIndex(column);
    CAPTURE(column);
    REQUIRE(rows[0][c] == column);
    for (int r = 1; r <= 2; ++r) {
      const double v = std::stod(rows[r][c]);
      CHECK(std::isfinite(v));
      CHECK(v >= 0.0);
    }
  }
  CHECK(rows[1][3] == "ok");
  // Different seeds, different data: the two drifts differ.
  CHECK(rows[1][4 + studyMetricIndex("drift_norm_m")] != rows[2][4 + studyMetricIndex("drift_norm_m")]);

  // The datasets are gone, the runs and the summary stay.
  CHECK_FALSE(std::filesystem::exists(o.out / "data" / "short-7"));
  CHECK(std::filesystem::exists(o.out / "runs" / "short-8" / "xi" / "trajectory.tum"));
  REQUIRE(study.summaries.size() == 1);
  CHECK(study.summaries[0].runs == 2);
  CHECK(study.summaries[0].metrics[studyMetricIndex("drift_norm_m")].count == 2);
  CHECK_THAT(dir.read("study/montecarlo.md"), Catch::Contains("| xi | 2 |"));

  // --xi-init-offset reached every run: its first xi is config/sim_robot.yaml's prior plus the offset,
  // and config_used.yaml records that prior.
  const Vec5 prior = (Vec5() << 0.0, 0.282, -0.282, 1.0, 1.0).finished();
  for (const char* seed : {"short-7", "short-8"}) {
    const std::vector<StampedXi> xi = XiReader(o.out / "runs" / seed / "xi" / "xi.csv").readAll();
    REQUIRE_FALSE(xi.empty());
    CHECK((xi.front().xi - (prior + offset)).cwiseAbs().maxCoeff() < 1e-9);
  }
  CHECK_THAT(dir.read("study/runs/short-7/xi/config_used.yaml"),
             Catch::Contains("xi_prior: [0.08, 0.422, -0.382, 1.2, 1.2]"));
  CHECK_THAT(dir.read("study/montecarlo.md"), Catch::Contains("xi prior mean offset by [0.08, 0.14, -0.1, 0.2, 0.2]"));
}

TEST_CASE("a study checks its options before simulating anything", "[study][montecarlo]") {
  const test::TempDir dir;
  MonteCarloOptions o = shortStudy(dir);
  o.overrides = {"filter.no_such_key=1"};
  CHECK_THROWS_AS(runMonteCarloStudy(o), InputError);
  o.overrides.clear();
  o.variants = {"xi", "nope"};
  CHECK_THROWS_WITH(runMonteCarloStudy(o), Catch::Contains("--variants"));
  o.variants = {"xi"};
  o.scenario = "nowhere";
  CHECK_THROWS_WITH(runMonteCarloStudy(o), Catch::Contains("--scenario"));
  o.scenario = "short";
  o.seeds = 0;
  CHECK_THROWS_WITH(runMonteCarloStudy(o), Catch::Contains("--seeds"));
  o.seeds = 1;
  o.xi_init_offset = (Vec5() << 0.0, -0.3, 0.3, 0.0, 0.0).finished();  // Y_l below Y_r
  CHECK_THROWS_WITH(runMonteCarloStudy(o), Catch::Contains("--xi-init-offset"));
  CHECK_FALSE(std::filesystem::exists(o.out));
}

TEST_CASE("a study with drawn robots records each seed's robot in montecarlo.csv and runs/<seed>/robot.yaml",
          "[study][montecarlo][drawn_robot]") {
  const test::TempDir dir;
  MonteCarloOptions o = shortStudy(dir);
  o.seeds = 1;
  o.first_seed = 12;
  o.draw_robots = true;
  o.keep_datasets = true;
  const MonteCarloStudy study = runMonteCarloStudy(o);
  REQUIRE(study.failed() == 0);
  REQUIRE(study.robots.size() == 1);
  const sim::DrawnRobot drawn = sim::drawRobot(12);
  CHECK(study.robots[0].imu_noise_factor == drawn.imu_noise_factor);

  std::stringstream csv(dir.read("study/montecarlo.csv"));
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  const auto fields = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream l(line);
    for (std::string f; std::getline(l, f, ',');) out.push_back(f);
    return out;
  };
  const std::vector<std::string> names = fields(header), values = fields(row);
  REQUIRE(names.size() == values.size());
  std::map<std::string, std::string> by_name;
  for (std::size_t i = 0; i < names.size(); ++i) by_name[names[i]] = values[i];
  CHECK(std::stod(by_name.at("imu_noise_factor")) == Approx(drawn.imu_noise_factor));
  CHECK(std::stod(by_name.at("imu_rate_hz")) == drawn.imu_rate_hz);
  CHECK(std::stod(by_name.at("wheel_rate_hz")) == drawn.wheel_rate_hz);
  CHECK(std::stod(by_name.at("wheel_smoothing_s")) == Approx(drawn.wheel_smoothing_s));
  CHECK(std::stod(by_name.at("track_width_error")) == Approx(drawn.track_width_error));
  CHECK(std::stod(by_name.at("alpha_scale")) == Approx(drawn.alpha_scale));
  CHECK(std::stol(by_name.at("estimate_jumps")) >= 0);
  CHECK(std::stol(by_name.at("divergence_recoveries")) >= 0);
  CHECK(names[4 + studyMetricIndex("cpu_s")] == "cpu_s");  // the metric columns keep their places

  // The dataset is the drawn robot's: its rates in config.yaml, what was drawn beside the truth.
  const std::string config = dir.read("study/data/short-12/config.yaml");
  CHECK_THAT(config, Catch::Contains("rate_hz: " + ConfigWriter::formatNumber(drawn.imu_rate_hz)));
  CHECK_THAT(config, Catch::Contains("track_width: " + ConfigWriter::formatNumber(0.376 * drawn.track_width_error)));
  CHECK_THAT(dir.read("study/data/short-12/truth/robot.yaml"), Catch::Contains("alpha_scale:"));
  CHECK(dir.read("study/runs/short-12/robot.yaml") == dir.read("study/data/short-12/truth/robot.yaml"));
  CHECK_THAT(study.markdown, Catch::Contains("## Drawn robots"));
  CHECK_THAT(study.markdown, Catch::Contains("Health of `xi`"));
}
