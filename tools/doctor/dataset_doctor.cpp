#include "tools/doctor/dataset_doctor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "tools/doctor/gravity_check.h"
#include "tools/doctor/imu_forward_axis.h"
#include "tools/doctor/imu_noise.h"
#include "tools/doctor/stream_timing.h"
#include "tools/doctor/yaw_rate_alignment.h"
#include "tools/eval/dead_reckoning.h"

namespace skidvio {
namespace {

// The verdict rules (docs/doctor.md "Verdicts").
constexpr double kRateTolerance = 0.20;          ///< measured rate vs config, relative
constexpr double kMaxGapShare = 0.01;            ///< share of spacings > 2x median
constexpr double kMaxGapS = 0.5;                 ///< s, longest tolerated gap (when over 2x median)
constexpr double kNoiseHighRatio = 1.5;          ///< measured / config density above: the filter over-trusts the IMU
constexpr double kNoiseLowRatio = 0.5;           ///< below: the config is pessimistic
constexpr double kMaxWhiteAutocorrelation = 0.3;  ///< |autocorrelation| at lags 2..10 of white noise at rest below
constexpr double kAllanMinStillS = 20.0;         ///< s, still period needed for an Allan deviation
constexpr double kGravityMagnitudeTolerance = 0.2;  ///< m/s^2
constexpr double kTiltWarnDeg = 5.0;
constexpr double kTiltFailDeg = 10.0;
constexpr double kMinYawRateStd = 0.05;          ///< rad/s of turning needed to align the yaw rates
constexpr double kMinYawCorrelation = 0.5;
constexpr double kTimeOffsetToleranceS = 0.02;
constexpr double kGainTolerance = 0.05;
constexpr double kForwardMinCorrelation = 0.3;   ///< forward-axis estimate usable above
constexpr double kForwardWarnDeg = 45.0;
constexpr double kMinBrightness = 40.0, kMaxBrightness = 215.0;
constexpr double kMaxSaturatedShare = 0.05, kMaxBlackShare = 0.20;
constexpr double kMinLaplacianVariance = 20.0;
constexpr double kMinTrackedFeatures = 30.0, kMinTrackLength = 3.0;

std::string format(const char* spec, double value) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), spec, value);
  return buf;
}
std::string f1(double v) { return format("%.1f", v); }
std::string f2(double v) { return format("%.2f", v); }
std::string f3(double v) { return format("%.3f", v); }
std::string g3(double v) { return format("%.3g", v); }
std::string vecText(const Vec3& v, const char* spec) {
  return "(" + format(spec, v.x()) + ", " + format(spec, v.y()) + ", " + format(spec, v.z()) + ")";
}
std::string percent(double share) { return format("%.0f %%", 100.0 * share); }
/// Per-axis densities as one number comparable to a config's per-axis density.
double axisRms(const Vec3& v) { return v.norm() / std::sqrt(3.0); }
nlohmann::json vecJson(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json matJson(const Mat3& R) {
  return {{R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}};
}
std::string rotationText(const Mat3& R) {
  std::string s = "[";
  for (int r = 0; r < 3; ++r) {
    s += r > 0 ? "; " : "";
    for (int c = 0; c < 3; ++c) s += (c > 0 ? " " : "") + format("%.0f", R(r, c) == 0.0 ? 0.0 : R(r, c));
  }
  return s + "]";
}

/// Everything the findings share.
struct Context {
  const DoctorInputs& in;
  const DoctorConfig& config;
  DoctorReport& report;
  ConfigPatch& patch;
  TimeNs t_origin_ns = 0;  ///< times in the report are seconds since this (the first IMU or wheel sample)
  double imu_dt_s = 0.0;
  double relative(TimeNs t_ns) const { return toSeconds(t_ns - t_origin_ns); }
};

Finding& add(Context& c, const std::string& id, const std::string& title) {
  c.report.findings.push_back({});
  Finding& f = c.report.findings.back();
  f.id = id;
  f.title = title;
  return f;
}

void raise(Finding& f, Verdict v) { f.verdict = std::max(f.verdict, v); }

/// Rate, jitter and gaps of one stream; returns its timing.
StreamTiming rateFinding(Context& c, const std::string& stream, const std::vector<TimeNs>& stamps,
                         std::optional<double> config_rate_hz, const char* config_key,
                         std::optional<Suggestion<double>>* patch_entry, std::size_t dropped) {
  const StreamTiming t = measureStreamTiming(stamps);
  Finding& f = add(c, "rate." + stream, stream + " rate");
  f.values = {{"samples", t.samples},          {"span_s", t.span_s},
              {"median_spacing_s", t.median_spacing_s}, {"rate_hz", t.rate_hz},
              {"mean_rate_hz", t.mean_rate_hz}, {"spacing_p5_ratio", t.spacing_p5_ratio},
              {"spacing_p95_ratio", t.spacing_p95_ratio}, {"gaps_over_2x_median", t.gaps_over_2x},
              {"dropped_samples", dropped}};
  if (config_rate_hz) f.values["config_rate_hz"] = *config_rate_hz;
  nlohmann::json gaps = nlohmann::json::array();
  for (const StreamGap& g : t.largest_gaps) gaps.push_back({{"t_s", c.relative(g.t_ns)}, {"length_s", g.length_s}});
  f.values["largest_gaps"] = gaps;
  if (t.samples < 2) {
    f.verdict = Verdict::kWarn;
    f.reason = std::to_string(t.samples) + " sample(s): no rate";
    return t;
  }
  f.reason = f1(t.rate_hz) + " Hz (median spacing " + f1(1e3 * t.median_spacing_s) + " ms)";
  if (config_rate_hz) {
    const double error = t.rateError(*config_rate_hz);
    f.reason += ", config " + std::string(config_key) + " " + g3(*config_rate_hz);
    if (std::abs(error) > kRateTolerance) {
      raise(f, Verdict::kWarn);
      f.reason += ": " + percent(std::abs(error)) + " off";
      *patch_entry = Suggestion<double>{roundSignificant(t.rate_hz, 3),
                                        "measured median spacing " + f1(1e3 * t.median_spacing_s) + " ms (config " +
                                            g3(*config_rate_hz) + " Hz)"};
    } else {
      f.reason += ": agrees";
    }
  }
  std::string gaps_line = "mean rate " + f1(t.mean_rate_hz) + " Hz, spacing p5/p95 " + f2(t.spacing_p5_ratio) + "/" +
                          f2(t.spacing_p95_ratio) + " x median, " + std::to_string(t.gaps_over_2x) +
                          " gaps > 2x median";
  if (!t.largest_gaps.empty()) {
    gaps_line += "; largest " + f3(t.largest_gaps.front().length_s) + " s at " +
                 f1(c.relative(t.largest_gaps.front().t_ns)) + " s";
    for (std::size_t k = 1; k < t.largest_gaps.size(); ++k) {
      const StreamGap& g = t.largest_gaps[k];
      if (g.length_s > 2.0 * t.median_spacing_s) gaps_line += ", " + f3(g.length_s) + " s at " + f1(c.relative(g.t_ns)) + " s";
    }
  }
  f.details.push_back(gaps_line);
  if (dropped > 0) f.details.push_back(std::to_string(dropped) + " duplicated or out-of-order samples dropped");
  const double gap_share = static_cast<double>(t.gaps_over_2x) / static_cast<double>(t.samples - 1);
  const double largest_s = t.largest_gaps.empty() ? 0.0 : t.largest_gaps.front().length_s;
  if (gap_share > kMaxGapShare || (largest_s > kMaxGapS && largest_s > 2.0 * t.median_spacing_s)) {
    raise(f, Verdict::kWarn);
    f.reason += "; gaps: " + std::to_string(t.gaps_over_2x) + " > 2x median, largest " +
                f3(t.largest_gaps.front().length_s) + " s";
  }
  return t;
}

void stillFinding(Context& c, const std::vector<StillPeriod>& periods) {
  Finding& f = add(c, "still_periods", "still periods");
  double total_s = 0.0;
  nlohmann::json list = nlohmann::json::array();
  std::string line;
  for (const StillPeriod& p : periods) {
    total_s += p.durationS();
    list.push_back({{"begin_s", c.relative(p.begin_ns)},
                    {"end_s", c.relative(p.end_ns)},
                    {"duration_s", p.durationS()},
                    {"filter_still_share", p.filter_still_share}});
    if (list.size() <= 8) line += (line.empty() ? "" : ", ") + f1(c.relative(p.begin_ns)) + "-" + f1(c.relative(p.end_ns)) + " s";
  }
  if (periods.size() > 8) line += ", ...";
  f.values = {{"count", periods.size()}, {"total_s", total_s}, {"periods", list}};
  if (periods.empty()) {
    f.verdict = Verdict::kWarn;
    f.reason = "none (both tracks under " + g3(c.config.still.detector.max_wheel_speed) +
               " m/s with a quiet IMU for >= " + g3(c.config.still.min_duration_s) +
               " s): no noise, bias or gravity at rest; the filter cannot initialize at rest";
    return;
  }
  f.reason = std::to_string(periods.size()) + " period(s), " + f1(total_s) + " s in all: " + line;
  double filter_s = 0.0;
  for (const StillPeriod& p : periods) filter_s += p.filter_still_share * p.durationS();
  f.values["filter_still_s"] = filter_s;
  if (filter_s < 0.9 * total_s) {
    raise(f, Verdict::kWarn);
    f.reason += "; the filter's own still test (max_gyro_norm " + g3(c.config.still.detector.max_gyro_norm) +
                " rad/s, max_accel_std " + g3(c.config.still.detector.max_accel_std) + " m/s^2) accepts only " +
                f1(filter_s) + " s of them: no zero-velocity updates or static initialization there";
  }
}

/// Gyro or accelerometer noise at rest and in motion against the config.
void noiseFinding(Context& c, const std::string& sensor, const char* unit, const Vec3& rest, const Vec3& motion,
                  const Vec3& autocorrelation, const Eigen::Vector3i& autocorrelation_lag, bool have_rest,
                  double rest_s, double config_density, const char* config_key,
                  std::optional<Suggestion<double>>& patch_entry) {
  Finding& f = add(c, "imu_noise." + sensor, sensor + " noise density");
  // Axes whose samples at rest are correlated carry a vibration (motion), not
  // white sensor noise: the density is taken over the white axes.
  double white_sum_sq = 0.0;
  int white_axes = 0;
  std::vector<std::string> coloured;
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(autocorrelation[axis]) < kMaxWhiteAutocorrelation) {
      white_sum_sq += rest[axis] * rest[axis];
      ++white_axes;
    } else {
      coloured.push_back(std::string(1, "xyz"[axis]) + " (autocorrelation " + f2(autocorrelation[axis]) +
                         " at lag " + std::to_string(autocorrelation_lag[axis]) + ", " +
                         f1(1.0 / (c.imu_dt_s * autocorrelation_lag[axis])) + " Hz or an alias; density " +
                         g3(rest[axis]) + ")");
    }
  }
  const double rest_value = white_axes > 0 ? std::sqrt(white_sum_sq / white_axes) : axisRms(rest);
  const double motion_value = axisRms(motion);
  f.values = {{"config", config_density}, {"motion_per_axis", vecJson(motion)}, {"motion", motion_value}};
  if (have_rest) {
    f.values["rest_per_axis"] = vecJson(rest);
    f.values["rest"] = rest_value;
    f.values["rest_norm"] = rest.norm();
  }
  const double measured = have_rest ? rest_value : motion_value;
  const double ratio = measured / config_density;
  f.values["ratio_to_config"] = ratio;
  f.reason = (have_rest ? "at rest " : "no still period; in motion ") + g3(measured) + " " + unit +
             (have_rest && white_axes < 3 && white_axes > 0 ? " (rms of the white axes)" : " (axis rms)") + ", config " + std::string(config_key) + " " + g3(config_density) + ": " + f2(ratio) + "x";
  if (have_rest) {
    f.details.push_back("at rest per axis " + vecText(rest, "%.3g") + " (norm " + g3(rest.norm()) + ") over " +
                        f1(rest_s) + " s");
    if (!coloured.empty()) {
      std::string line = "not white at rest, left out: axis";
      for (const std::string& axis : coloured) line += " " + axis + ",";
      line.pop_back();
      f.details.push_back(line + ": a vibration or rocking of the robot at rest, not sensor noise");
    }
    f.values["rest_autocorrelation"] = vecJson(autocorrelation);
    f.values["rest_white_axes"] = white_axes;
  }
  f.details.push_back("in motion (residual about a short moving average) per axis " + vecText(motion, "%.3g") + ", rms " +
                      g3(motion_value) + " " + unit +
                      (have_rest && rest_value > 0 ? ", " + f1(motion_value / rest_value) + "x the rest value" : "") +
                      ": vibration and unmodelled motion");
  const bool motion_above_config = motion_value > config_density;
  if (ratio < kNoiseLowRatio && motion_above_config) {
    f.reason += ": below the config at rest, but " + g3(motion_value) + " in motion: keep the config";
  } else if (ratio > kNoiseHighRatio || ratio < kNoiseLowRatio) {
    raise(f, Verdict::kWarn);
    f.reason += ratio > 1.0 ? ": the config is optimistic, the filter over-trusts the IMU"
                            : ": the config is pessimistic";
    std::string reason = have_rest ? "measured at rest over " + f1(rest_s) + " s (config " + g3(config_density) +
                                         "); in motion " + g3(motion_value)
                                   : "measured in motion, no still period (config " + g3(config_density) + ")";
    patch_entry = Suggestion<double>{roundSignificant(measured, 3), reason};
  }
}

void allanFinding(Context& c, const std::vector<StillPeriod>& periods) {
  Finding& f = add(c, "imu_noise.allan", "Allan deviation");
  const auto longest = std::max_element(periods.begin(), periods.end(), [](const StillPeriod& a, const StillPeriod& b) {
    return a.durationS() < b.durationS();
  });
  if (longest == periods.end() || longest->durationS() < kAllanMinStillS) {
    f.reason = periods.empty() ? "no still period"
                               : "the longest still period (" + f1(longest->durationS()) +
                                     " s) is too short (needs >= " + f1(kAllanMinStillS) + " s)";
    f.values = {{"computed", false}};
    return;
  }
  const ImuAllanDeviation allan = measureAllanDeviation(c.in.imu, *longest, c.imu_dt_s);
  f.reason = "over " + f1(longest->durationS()) + " s from " + f1(c.relative(longest->begin_ns)) +
             " s: white noise at tau = 1 s gyro " + g3(axisRms(allan.gyro_density)) + " rad/s/sqrt(Hz), accel " +
             g3(axisRms(allan.accel_density)) + " m/s^2/sqrt(Hz)";
  nlohmann::json gyro = nlohmann::json::array(), accel = nlohmann::json::array();
  for (std::size_t i = 0; i < allan.gyro.tau_s.size(); ++i) {
    gyro.push_back({{"tau_s", allan.gyro.tau_s[i]}, {"adev", vecJson(allan.gyro.adev[i])}});
    accel.push_back({{"tau_s", allan.accel.tau_s[i]}, {"adev", vecJson(allan.accel.adev[i])}});
  }
  f.values = {{"computed", true},
              {"period_s", longest->durationS()},
              {"gyro_density_per_axis", vecJson(allan.gyro_density)},
              {"accel_density_per_axis", vecJson(allan.accel_density)},
              {"gyro", gyro},
              {"accel", accel}};
}

}  // namespace

DoctorReport diagnoseDataset(const DoctorInputs& in, const DoctorConfig& config, const std::string& dataset_name,
                             const std::string& config_name) {
  DoctorReport report;
  report.dataset = dataset_name;
  report.config = config_name;
  ConfigPatch patch;
  Context c{in, config, report, patch};
  const RobotConfig& robot = config.robot;
  if (in.imu.empty() || in.wheels.empty()) throw std::invalid_argument("diagnoseDataset: imu0 or wheel0 is empty");
  c.t_origin_ns = std::min(in.imu.front().t_ns, in.wheels.front().t_ns);

  // 1. Rates.
  std::vector<TimeNs> imu_stamps, wheel_stamps;
  for (const ImuSample& s : in.imu) imu_stamps.push_back(s.t_ns);
  for (const WheelSample& s : in.wheels) wheel_stamps.push_back(s.t_ns);
  const StreamTiming imu_timing = rateFinding(c, "imu0", imu_stamps, robot.imu.rate_hz, "imu.rate_hz",
                                              &patch.imu_rate_hz, in.imu_stats.dropped());
  rateFinding(c, "wheel0", wheel_stamps, robot.wheels.rate_hz, "wheels.rate_hz", &patch.wheels_rate_hz,
              in.wheel_stats.dropped());
  if (in.has_images || in.has_tracks) {
    rateFinding(c, "cam0", in.has_images ? in.image_stamps : in.track_stamps, robot.camera.rate_hz,
                "camera.rate_hz", &patch.camera_rate_hz, 0);
  }
  if (in.has_gps) {
    std::optional<Suggestion<double>> unused;
    rateFinding(c, "gps0", in.gps_stamps, std::nullopt, "", &unused, 0);
  }
  c.imu_dt_s = imu_timing.median_spacing_s;

  // 2. Still periods and the IMU noise.
  const std::vector<StillPeriod> still = findStillPeriods(in.imu, in.wheels, config.still);
  stillFinding(c, still);
  const ImuRestNoise rest = measureRestNoise(in.imu, still, c.imu_dt_s);
  const ImuMotionNoise motion = measureMotionNoise(in.imu, still, c.imu_dt_s);
  const bool have_rest = rest.samples > 1;
  noiseFinding(c, "gyro", "rad/s/sqrt(Hz)", rest.gyro_density, motion.gyro_density, rest.gyro_autocorrelation,
               rest.gyro_autocorrelation_lag, have_rest, rest.duration_s,
               robot.imu.gyroscope_noise_density, "imu.gyroscope_noise_density", patch.gyroscope_noise_density);
  if (have_rest) {
    Finding& gyro = report.findings.back();
    gyro.values["bias"] = vecJson(rest.gyro_bias);
    gyro.values["bias_spread"] = rest.gyro_bias_spread;
    gyro.details.push_back("gyro bias at rest " + vecText(rest.gyro_bias, "%.3g") + " rad/s" +
                           (still.size() > 1 ? ", moving by up to " + g3(rest.gyro_bias_spread) + " between stops" : ""));
  }
  noiseFinding(c, "accel", "m/s^2/sqrt(Hz)", rest.accel_density, motion.accel_density, rest.accel_autocorrelation,
               rest.accel_autocorrelation_lag, have_rest, rest.duration_s,
               robot.imu.accelerometer_noise_density, "imu.accelerometer_noise_density",
               patch.accelerometer_noise_density);
  allanFinding(c, still);

  // 3. Gravity.
  const Mat3 R_O_I = robot.T_I_O.R.transpose();
  Vec3 mean_force = rest.mean_accel;
  if (!have_rest) {
    mean_force.setZero();
    for (const ImuSample& s : in.imu) mean_force += s.a_m;
    mean_force /= static_cast<double>(in.imu.size());
  }
  const GravityCheck gravity = checkGravity(mean_force, have_rest, R_O_I, robot.imu.gravity_magnitude);
  {
    Finding& f = add(c, "gravity.magnitude", "gravity magnitude");
    f.values = {{"at_rest", have_rest}, {"magnitude", gravity.magnitude}, {"config", robot.imu.gravity_magnitude}};
    f.reason = std::string(have_rest ? "at rest " : "whole-run mean (no still period) ") + f3(gravity.magnitude) +
               " m/s^2, config imu.gravity_magnitude " + f3(robot.imu.gravity_magnitude);
    if (std::abs(gravity.magnitude_error) > kGravityMagnitudeTolerance) {
      raise(f, Verdict::kWarn);
      f.reason += ": off by " + f2(gravity.magnitude_error) + " m/s^2 (accelerometer scale or bias, or not at rest)";
    }
  }
  Finding& direction = add(c, "gravity.direction", "gravity direction");
  direction.values = {{"at_rest", have_rest},
                      {"mean_specific_force_I", vecJson(gravity.mean_specific_force_I)},
                      {"up_O", vecJson(gravity.up_O)},
                      {"tilt_deg", gravity.tilt_deg}};
  direction.reason = std::string(have_rest ? "at rest" : "from the whole-run mean (no still period; level driving averages to gravity)") +
                     ", up in O through T_I_O is " + vecText(gravity.up_O, "%.3f") + ", " + f1(gravity.tilt_deg) +
                     " deg from +z of O";
  const bool rotation_wrong = gravity.tilt_deg > kTiltFailDeg;
  if (rotation_wrong) {
    direction.verdict = Verdict::kFail;
    direction.reason += ": the IMU rotation in T_I_O is probably wrong";
  } else if (gravity.tilt_deg > kTiltWarnDeg) {
    direction.verdict = Verdict::kWarn;
    direction.reason += ": the ground was sloped at rest, or T_I_O is tilted";
  }
  // The rotation the yaw rate is taken about: the config's, unless gravity says it is wrong.
  Mat3 R_O_I_used = rotation_wrong ? bestAxisAlignedRotation(gravity.up_I, std::nullopt, R_O_I) : R_O_I;
  const std::size_t direction_index = report.findings.size() - 1;

  // 4. Yaw rate: gyro against wheels.
  const double b_eff = robot.kinematics.xi_prior[XiIndex::Y_l] - robot.kinematics.xi_prior[XiIndex::Y_r];
  const Vec3 yaw_axis_I = R_O_I_used.row(2).transpose();
  const Vec3 bias = have_rest ? rest.gyro_bias : Vec3::Zero();
  std::optional<YawRateAlignment> yaw;
  try {
    yaw = alignYawRates(in.imu, in.wheels, yaw_axis_I, bias, b_eff);
  } catch (const std::invalid_argument& e) {
    Finding& f = add(c, "yaw_rate.correlation", "yaw rate, gyro vs wheels");
    f.verdict = Verdict::kWarn;
    f.reason = e.what();
  }
  double offset_s = 0.0, smoothing_s = 0.0;
  if (yaw) {
    const bool usable = yaw->gyro_yaw_rate_std >= kMinYawRateStd && yaw->raw.correlation >= kMinYawCorrelation;
    Finding& corr = add(c, "yaw_rate.correlation", "yaw rate, gyro vs wheels");
    corr.values = {{"correlation", yaw->raw.correlation}, {"gyro_yaw_rate_std", yaw->gyro_yaw_rate_std},
                   {"wheel_yaw_rate_std", yaw->wheel_yaw_rate_std}, {"b_eff", b_eff},
                   {"grid_samples", yaw->grid_samples}, {"gyro_bias_removed", have_rest}};
    corr.reason = "correlation " + f3(yaw->raw.correlation) + " at the best lag (yaw rates' std gyro " +
                  f3(yaw->gyro_yaw_rate_std) + ", wheels " + f3(yaw->wheel_yaw_rate_std) + " rad/s, b_eff " +
                  f3(b_eff) + " m)";
    if (rotation_wrong) corr.details.push_back("gyro taken about the suggested rotation's z (gravity check failed)");
    if (!have_rest) corr.details.push_back("no still period: the gyro bias is not removed");
    if (yaw->gyro_yaw_rate_std < kMinYawRateStd) {
      raise(corr, Verdict::kWarn);
      corr.reason += ": too little turning to measure offset and gain";
    } else if (yaw->raw.correlation < -kMinYawCorrelation) {
      raise(corr, Verdict::kFail);
      corr.reason += ": the wheel yaw rate has the opposite sign: left and right swapped, or O's z points down";
    } else if (yaw->raw.correlation < kMinYawCorrelation) {
      raise(corr, Verdict::kWarn);
      corr.reason += ": they barely agree (wheel signs, b_eff or T_I_O)";
    }

    Finding& offset = add(c, "yaw_rate.time_offset", "wheel time offset");
    offset_s = yaw->suggestedTimeOffsetS();
    offset.values = {{"wheel_lag_s", yaw->raw.lag_s}, {"suggested_time_offset_s", offset_s},
                     {"lag_at_limit", yaw->raw.lag_at_limit}};
    offset.reason = "the wheel yaw rate " + std::string(yaw->raw.lag_s >= 0 ? "lags" : "leads") + " the gyro by " +
                    f3(std::abs(yaw->raw.lag_s)) + " s: wheels.time_offset_s " + f3(offset_s);
    if (!usable) {
      offset.reason += " (not reliable, see the correlation)";
      offset_s = 0.0;
    } else if (yaw->raw.lag_at_limit) {
      raise(offset, Verdict::kWarn);
      offset.reason += ": at the edge of the searched +-1 s, the offset may be larger";
    } else if (std::abs(offset_s - robot.wheels.time_offset_s) <= kTimeOffsetToleranceS) {
      // The measurement is on the raw stamps: a config that already shifts
      // them by about this much agrees.
      if (robot.wheels.time_offset_s != 0.0)
        offset.reason += ", the config's wheels.time_offset_s " + f3(robot.wheels.time_offset_s) + ": agrees";
      offset_s = robot.wheels.time_offset_s;
    } else if (std::abs(offset_s) > kTimeOffsetToleranceS || robot.wheels.time_offset_s != 0.0) {
      raise(offset, Verdict::kWarn);
      if (robot.wheels.time_offset_s != 0.0)
        offset.reason += ", the config says " + f3(robot.wheels.time_offset_s);
      patch.wheels_time_offset_s = Suggestion<double>{
          std::round(offset_s * 1000.0) / 1000.0,
          "wheel yaw rate lags the gyro by " + f3(yaw->raw.lag_s) + " s (correlation " + f3(yaw->raw.correlation) + ")"};
    } else {
      offset_s = 0.0;
    }

    Finding& smooth = add(c, "yaw_rate.smoothing", "wheel stream smoothing");
    nlohmann::json fits = nlohmann::json::array();
    std::string line = "correlation against the gyro's moving averages:";
    for (const YawRateMatch& m : yaw->smoothed) {
      fits.push_back({{"window_s", m.smoothing_s}, {"correlation", m.correlation}, {"lag_s", m.lag_s}});
      line += " " + g3(m.smoothing_s) + " s " + f3(m.correlation) + ",";
    }
    line.pop_back();
    smooth.values = {{"raw_correlation", yaw->raw.correlation}, {"moving_averages", fits},
                     {"smoothed", yaw->smoothing.has_value()}};
    smooth.details.push_back(line);
    if (yaw->smoothing) {
      smoothing_s = yaw->smoothing->smoothing_s;
      smooth.values["matching_window_s"] = smoothing_s;
      raise(smooth, Verdict::kWarn);
      smooth.reason = "the wheel stream looks like smoothed controller odometry (matches a " + g3(smoothing_s) +
                      " s moving average of the gyro: correlation " + f3(yaw->smoothing->correlation) +
                      " against " + f3(yaw->raw.correlation) + " raw, at lag " + f3(yaw->smoothing->lag_s) +
                      " s); raw encoder speeds (joint states) are better if the robot records them";
    } else {
      smooth.reason = "raw gyro fits as well as any moving average (" + f3(yaw->raw.correlation) +
                      "): the wheel stream is not smoothed beyond the gyro's bandwidth";
    }

    Finding& track = add(c, "yaw_rate.effective_track", "effective track");
    const double measured_b = b_eff * yaw->gain;
    track.values = {{"gain", yaw->gain}, {"b_eff_config", b_eff}, {"b_eff_measured", measured_b}};
    track.reason = "wheel yaw rate = " + f3(yaw->gain) + " x gyro" +
                   (yaw->smoothing ? " (its " + g3(smoothing_s) + " s moving average)" : "") +
                   ": effective track " + f3(measured_b) + " m, config Y_l - Y_r " + f3(b_eff) + " m";
    if (usable && std::abs(yaw->gain - 1.0) > kGainTolerance) {
      raise(track, Verdict::kWarn);
      Xi xi = robot.kinematics.xi_prior;
      xi[XiIndex::Y_l] = roundSignificant(xi[XiIndex::Y_l] * yaw->gain, 4);
      xi[XiIndex::Y_r] = roundSignificant(xi[XiIndex::Y_r] * yaw->gain, 4);
      patch.xi_prior = Suggestion<Xi>{xi, "Y_l, Y_r scaled by the yaw-rate gain " + f3(yaw->gain) +
                                              ": effective track " + f3(measured_b) + " m (was " + f3(b_eff) + ")"};
    } else if (!usable) {
      track.reason += " (not reliable, see the correlation)";
    }
  }

  // The rotation about z: the robot's forward axis from driving.
  const ForwardAxisEstimate forward = estimateForwardAxis(in.imu, in.wheels, gravity.up_I, offset_s, smoothing_s);
  const bool forward_usable = forward.valid && forward.correlation >= kForwardMinCorrelation;
  {
    Finding& f = add(c, "imu_axes.forward", "IMU forward axis");
    f.values = {{"valid", forward.valid}, {"forward_I", vecJson(forward.forward_I)},
                {"correlation", forward.correlation}, {"wheel_accel_std", forward.wheel_accel_std}};
    if (!forward_usable) {
      f.reason = "not measurable (the accelerometer does not follow the wheels' speed changes: correlation " +
                 f2(forward.correlation) + ")";
    } else {
      const Vec3 forward_O = R_O_I_used * forward.forward_I;
      const double angle = std::acos(std::clamp(forward_O.x(), -1.0, 1.0)) * 180.0 / M_PI;
      f.values["angle_to_x_O_deg"] = angle;
      f.reason = "speed changes show forward as " + vecText(forward_O, "%.2f") + " in O through T_I_O, " + f1(angle) +
                 " deg from +x of O (correlation " + f2(forward.correlation) + ")";
      if (rotation_wrong) f.reason = "in I " + vecText(forward.forward_I, "%.2f") + " (correlation " + f2(forward.correlation) + "): used for the suggested rotation";
      if (angle > kForwardWarnDeg && !rotation_wrong) {
        raise(f, Verdict::kWarn);
        f.reason += ": T_I_O's rotation about z looks wrong";
      }
    }
  }
  if (rotation_wrong) {
    const Mat3 suggested =
        bestAxisAlignedRotation(gravity.up_I, forward_usable ? std::optional<Vec3>(forward.forward_I) : std::nullopt, R_O_I);
    R_O_I_used = suggested;
    const Mat3 R_I_O = suggested.transpose();
    Finding& dir = report.findings[direction_index];
    dir.values["suggested_R_I_O"] = matJson(R_I_O);
    dir.values["suggested_tilt_deg"] = checkGravity(mean_force, have_rest, suggested, robot.imu.gravity_magnitude).tilt_deg;
    dir.details.push_back("mean specific force in I " + vecText(gravity.mean_specific_force_I, "%.3f") + " m/s^2");
    dir.details.push_back("suggested axis-aligned T_I_O rotation R_I_O = " + rotationText(R_I_O) + " (rows), " +
                          f1(dir.values["suggested_tilt_deg"].get<double>()) + " deg from +z; " +
                          (forward_usable ? "its rotation about z from the speed changes"
                                          : "its rotation about z is a guess (nearest to the config's)"));
    // The offset between the IMU and O, measured in the robot's axes, is kept:
    // the old rotation said how the user's numbers were meant.
    const Vec3 p_O_offset = R_O_I * robot.T_I_O.p;
    const Pose T_I_O(R_I_O, R_I_O * p_O_offset);
    patch.T_I_O = Suggestion<Pose>{
        T_I_O, std::string(have_rest ? "gravity at rest is " : "the whole-run mean specific force is ") + f1(gravity.tilt_deg) +
                   " deg from +z of O through the config's rotation; translation re-expressed in the new IMU axes "
                   "(same offset in robot axes): check it, and camera.T_cam_imu, which refers to the same IMU frame"};
  }

  // Dead reckoning: a baseline of what wheels and gyro alone give.
  {
    Finding& f = add(c, "dead_reckoning", "2-D dead reckoning");
    const std::vector<StampedPose> wheel_gyro = deadReckonWheelGyro(in.imu, in.wheels, R_O_I_used, bias, offset_s);
    const std::vector<StampedPose> wheel_only = deadReckonWheels(in.wheels, b_eff);
    double length = 0.0;
    for (std::size_t k = 1; k < wheel_only.size(); ++k) length += (wheel_only[k].T.p - wheel_only[k - 1].T.p).norm();
    const Vec3 p_gyro = wheel_gyro.empty() ? Vec3::Zero() : wheel_gyro.back().T.p;
    const Vec3 p_wheel = wheel_only.empty() ? Vec3::Zero() : wheel_only.back().T.p;
    f.values = {{"path_length_m", length}, {"final_wheel_gyro_m", vecJson(p_gyro)}, {"final_wheels_m", vecJson(p_wheel)}};
    f.reason = "path " + f1(length) + " m; final position wheels+gyro (" + f2(p_gyro.x()) + ", " + f2(p_gyro.y()) +
               ") m, wheels alone (" + f2(p_wheel.x()) + ", " + f2(p_wheel.y()) + ") m";
    f.details.push_back("wheels+gyro uses the rest bias" + std::string(offset_s != 0.0 ? " and the suggested time offset" : "") +
                        (rotation_wrong ? " and the suggested rotation" : ""));
  }

  // 5. Camera.
  if (in.has_images) {
    const ImageStreamStatistics& s = in.image_statistics;
    Finding& f = add(c, "camera.images", "camera images");
    f.values = {{"measured_images", s.images}, {"every_nth", in.image_step},  {"width", s.width},
                {"height", s.height},          {"mean_brightness", s.mean_brightness},
                {"saturated_share", s.saturated_share}, {"black_share", s.black_share},
                {"laplacian_variance", s.laplacian_variance}, {"features", s.features},
                {"min_features", s.min_features}, {"num_features", config.frontend.num_features}};
    f.reason = std::to_string(s.images) + " images (1 in " + std::to_string(in.image_step) + "): brightness " +
               f1(s.mean_brightness) + ", saturated " + percent(s.saturated_share) + ", black " +
               percent(s.black_share) + ", sharpness " + f1(s.laplacian_variance) + ", features " +
               f1(s.features) + " of " + std::to_string(config.frontend.num_features) + " (min " +
               std::to_string(s.min_features) + ")";
    std::vector<std::string> problems;
    if (s.mean_brightness < kMinBrightness) problems.push_back("dark");
    if (s.mean_brightness > kMaxBrightness) problems.push_back("bright");
    if (s.saturated_share > kMaxSaturatedShare) problems.push_back("over-exposed");
    if (s.black_share > kMaxBlackShare) problems.push_back("under-exposed");
    if (s.laplacian_variance < kMinLaplacianVariance) problems.push_back("blurred or featureless");
    if (s.features < config.frontend.num_features / 3.0) problems.push_back("few corners");
    if (!problems.empty()) {
      raise(f, Verdict::kWarn);
      f.reason += ":";
      for (const std::string& p : problems) f.reason += " " + p + ",";
      f.reason.pop_back();
    }
    f.details.push_back("medians over the measured images; corners from the frontend's grid FAST detector");
  } else if (in.has_tracks) {
    const TrackStreamStatistics& s = in.track_statistics;
    Finding& f = add(c, "camera.tracks", "camera tracks");
    f.values = {{"frames", s.frames}, {"features_per_frame", s.features_per_frame}, {"min_features", s.min_features},
                {"tracks", s.tracks}, {"track_length", s.track_length}, {"track_length_p90", s.track_length_p90}};
    f.reason = std::to_string(s.frames) + " frames, median " + f1(s.features_per_frame) + " features per frame (min " +
               std::to_string(s.min_features) + "), " + std::to_string(s.tracks) + " tracks of median " +
               f1(s.track_length) + " frames (p90 " + f1(s.track_length_p90) + ")";
    if (s.features_per_frame < kMinTrackedFeatures || s.track_length < kMinTrackLength) {
      raise(f, Verdict::kWarn);
      f.reason += ": too few or too short tracks for the MSCKF";
    }
  }

  report.patch_yaml = configPatchYaml(
      patch, "skidvio doctor: suggested changes to " + config_name + ", measured on " + dataset_name +
                 "\nmerge them into the config; the times are on the dataset's stamps as recorded");
  return report;
}

}  // namespace skidvio
