#include <catch2/catch.hpp>

#include <cmath>

#include "tools/eval/evaluation_report.h"
#include "tools/eval/evaluation_report_format.h"
#include "tools/eval/roll_pitch_error.h"

using namespace skidvio;

namespace {

Mat3 Rx(double a) { return Exp(Vec3(a, 0, 0)); }
Mat3 Ry(double a) { return Exp(Vec3(0, a, 0)); }
Mat3 Rz(double a) { return Exp(Vec3(0, 0, a)); }
Mat3 zyx(double yaw, double pitch, double roll) { return Rz(yaw) * Ry(pitch) * Rx(roll); }

constexpr double kDeg = M_PI / 180.0;

}  // namespace

TEST_CASE("rollPitch recovers Z-Y-X Euler roll and pitch, at ordinary and edge angles", "[eval][rollpitch]") {
  for (const auto& [yaw, pitch, roll] : std::vector<std::tuple<double, double, double>>{
           {0.3, 0.1, -0.2}, {-2.5, -0.4, 0.35}, {3.1, 0.0, 0.0}, {0.0, 1.5, 0.2}, {1.0, -0.2, 3.1}, {0, 0, -3.1}}) {
    const RollPitch rp = rollPitch(zyx(yaw, pitch, roll));
    CHECK(rp.roll_rad == Approx(roll).margin(1e-12));
    CHECK(rp.pitch_rad == Approx(pitch).margin(1e-12));
  }
}

TEST_CASE("roll/pitch error ignores yaw and translation of G and measures a body tilt", "[eval][rollpitch]") {
  AssociatedPoses poses;
  double tilt_sq_sum = 0.0;
  for (int i = 0; i < 20; ++i) {
    const double t = 0.3 * i;
    const double pitch = 0.1 * std::sin(t);
    const Pose gt(zyx(0.4 * t, pitch, 0.15 * std::cos(t)), Vec3(t, std::sin(t), 0.1 * t));
    // Up seen in O is g = (-sin p, ., .); a turn by d about x moves it by
    // acos(sin^2 p + cos^2 p cos d), less than d when pitched.
    const double tilt = std::acos(std::pow(std::sin(pitch), 2) + std::pow(std::cos(pitch), 2) * std::cos(2.0 * kDeg));
    tilt_sq_sum += tilt * tilt;
    // A yaw and translation of the whole trajectory (what pos-yaw alignment removes) plus a roll error of 2 deg.
    const Pose T_yaw(Rz(0.7), Vec3(5, -3, 1));
    Pose est = T_yaw * gt;
    est.R = est.R * Rx(2.0 * kDeg);
    poses.t_ns.push_back(fromSeconds(t));
    poses.gt.push_back(gt);
    poses.est.push_back(est);
  }
  const RollPitchError e = rollPitchError(poses);
  CHECK(e.roll_deg.count == 20);
  CHECK(e.roll_deg.rmse == Approx(2.0).epsilon(1e-9));
  CHECK(e.roll_deg.max == Approx(2.0).epsilon(1e-9));
  CHECK(e.pitch_deg.max == Approx(0.0).margin(1e-9));
  CHECK(e.tilt_deg.rmse == Approx(std::sqrt(tilt_sq_sum / 20.0) / kDeg).epsilon(1e-6));
  CHECK(e.tilt_deg.rmse < 2.0);

  // A pitch error with zero roll (R Ry(d) is then a pure pitch change).
  for (std::size_t i = 0; i < poses.gt.size(); ++i) {
    poses.gt[i].R = zyx(0.2 * static_cast<double>(i), 0.05 * static_cast<double>(i), 0.0);
    poses.est[i].R = Rz(-1.2) * poses.gt[i].R * Ry(-3.0 * kDeg);
  }
  const RollPitchError p = rollPitchError(poses);
  CHECK(p.roll_deg.max == Approx(0.0).margin(1e-9));
  CHECK(p.pitch_deg.rmse == Approx(3.0).epsilon(1e-9));
  CHECK(p.tilt_deg.rmse == Approx(3.0).epsilon(1e-9));
}

TEST_CASE("roll error wraps around +-180 deg", "[eval][rollpitch]") {
  AssociatedPoses poses;
  poses.t_ns = {0, 1};
  poses.gt = {Pose(zyx(0, 0, 179 * kDeg), Vec3::Zero()), Pose(zyx(0, 0, -179 * kDeg), Vec3::Zero())};
  poses.est = {Pose(zyx(0, 0, -179 * kDeg), Vec3::Zero()), Pose(zyx(0, 0, 179.5 * kDeg), Vec3::Zero())};
  const RollPitchError e = rollPitchError(poses);
  CHECK(e.roll_deg.max == Approx(2.0).epsilon(1e-9));
  CHECK(e.roll_deg.mean == Approx(1.75).epsilon(1e-9));
  CHECK(e.tilt_deg.max == Approx(2.0).epsilon(1e-9));
}

TEST_CASE("evaluate() reports roll and pitch with the ground-truth part", "[eval][rollpitch]") {
  EvaluationInputs in;
  in.estimate_name = "est";
  for (int i = 0; i < 10; ++i) {
    const Pose gt(zyx(0.1 * i, 0.0, 0.0), Vec3(i, 0, 0));
    in.groundtruth.push_back({fromSeconds(0.1 * i), gt});
    in.estimate.push_back({fromSeconds(0.1 * i), Pose(gt.R * Rx(1.0 * kDeg), gt.p)});
  }
  const EvaluationReport r = evaluate(in);
  REQUIRE(r.trajectory);
  CHECK(r.trajectory->roll_pitch.roll_deg.rmse == Approx(1.0).epsilon(1e-9));
  CHECK(r.trajectory->roll_pitch.pitch_deg.count == 10);
  CHECK_THAT(evaluationReportJson(r), Catch::Contains("\"roll_pitch_deg\""));
  CHECK_THAT(evaluationReportMarkdown(r), Catch::Contains("| roll (deg) | 1.0000 |"));
}
