#include "tools/run/run_report.h"

#include <algorithm>
#include <fstream>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace skidvio {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

namespace {

// A memory line of /proc/self/status ("VmHWM:", "VmRSS:"), MB; 0 if unknown.
double procStatusMegabytes(const std::string& key) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(key.size())) / 1024.0;  // kB
  }
  return 0.0;
}

}  // namespace

double peakResidentMegabytes() { return procStatusMegabytes("VmHWM:"); }

double residentMegabytes() { return procStatusMegabytes("VmRSS:"); }

std::string runReportMarkdown(const RunSummary& s, const KeyframeCost& cost,
                              const CameraTimeOffsetEstimate& t_d, const std::optional<RunAccuracy>& acc,
                              const ProcessMemory& memory, const std::optional<GpsComparison>& gps,
                              const std::optional<WheelTimeOffset>& offset) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3);
  const EstimatorCounters& c = s.counters;
  const char* camera = s.camera_used == CameraSource::kTracks   ? "cam0/tracks.csv"
                       : s.camera_used == CameraSource::kImages ? "cam0 images (frontend)"
                                                                : "none (wheel-inertial)";
  out << "# skidvio run report\n\n";
  if (s.interrupted)
    out << "**Interrupted** after " << s.data_duration_s
        << " s of data (SIGINT/SIGTERM): every file covers the data up to there, no further.\n\n";
  out << "## Data\n\n"
      << "| | |\n| --- | --- |\n"
      << "| duration | " << s.data_duration_s << " s |\n"
      << "| camera input | " << camera << " |\n";
  if (s.ground_rows) {
    out << "| ground rows | on: the camera is " << s.camera_over_ground_m
        << " m above the ground plane of the odometer frame (T_I_O, T_I_C); ";
    if (s.ground_offset_sigma_m > 0.0) {
      out << "the ground was estimated " << 100.0 * s.ground_offset_m << " cm from that plane (sigma "
          << 100.0 * s.ground_offset_sigma_m
          << " cm, at the end); with a good IMU more than 1 cm means T_I_O's height is off, with a noisy one the "
             "filter's scale moves it too (docs/msckf_update.md \"Ground offset\") |\n";
    } else {
      out << "the rows take this as exact, an error of 1 cm is a scale error of 1 cm over this height |\n";
    }
  }
  out
      << "| IMU / wheel / camera samples | " << c.imu_samples << " / " << c.wheel_samples << " / " << c.frames << " |\n"
      << "| dropped by the readers (dup./out of order/jumped ahead) | " << s.imu_stats.dropped() << " IMU, " << s.wheel_stats.dropped()
      << " wheel, " << s.camera_stats.dropped() << " camera |\n"
      << "| dropped by the estimator (non-finite/order) | " << c.imu_dropped << " IMU, " << c.wheel_dropped << " wheel, "
      << c.frames_dropped << " frames |\n";
  if (s.unreadable_images > 0)
    out << "| **images that could not be loaded** (each cost its frame) | " << s.unreadable_images << "; the first: "
        << s.first_unreadable_image << " |\n";
  out << "\n";

  out << "## Timing\n\n| | |\n| --- | --- |\n"
      << "| wall time | " << s.wall_s << " s (" << (s.wall_s > 0 ? s.data_duration_s / s.wall_s : 0.0)
      << "x real time) |\n"
      << "| CPU (the run's thread) | " << s.cpu_s << " s, " << (s.data_duration_s > 0 ? s.cpu_s / s.data_duration_s : 0.0)
      << " s per s of data |\n"
      << "| estimator (keyframe stages) | " << s.estimator_cpu_s << " s |\n";
  if (s.decode_ms.count() > 0) {
    auto row = [&](const char* what, const LatencyHistogram& h) {
      out << "| " << what << " | " << 1e-3 * h.totalMs() << " s for " << h.count() << " images; per image median "
          << h.quantileMs(0.5) << " ms, p99 " << h.quantileMs(0.99) << " ms, max " << h.maxMs() << " ms |\n";
    };
    row("image read + decode (CPU)", s.decode_ms);
    row("frontend tracking (CPU)", s.tracking_ms);
  }
  out
      << "| estimator per keyframe | median " << cost.median_ms << " ms, p99 " << cost.p99_ms << " ms, max "
      << cost.max_ms << " ms |\n"
      << "| resident memory of the process (compare, demo, montecarlo: the whole study's) | " << memory.end_of_data_mb
      << " MB at the end of the data, peak " << memory.peak_mb << " MB |\n\n";

  out << "## Estimator\n\n| | |\n| --- | --- |\n"
      << "| keyframes | " << c.keyframes << " (" << c.wheel_keyframes << " wheel-inertial), " << c.frames_skipped
      << " frames skipped |\n"
      << "| zero-velocity updates | " << c.zero_velocity_updates << " |\n"
      << "| odometry constraints | " << c.odometry_applied << " applied, " << c.odometry_gated_out
      << " rejected by the gate, " << c.odometry_gaps << " skipped for wheel gaps, " << c.xi_releases << " xi releases |\n"
      << "| manifold constraints | " << c.manifold_applied << " applied, " << c.manifold_gated_out
      << " rejected by the gate, " << c.manifold_reanchors << " re-anchorings |\n"
      << "| MSCKF features | " << c.msckf_features_used << " used, " << c.msckf_gated_out << " gated out, "
      << c.msckf_triangulation_failed << " not triangulated, " << c.msckf_ground_rows << " with a ground row ("
      << c.msckf_ground_rejected << " ground rows refused by the gate), " << c.msckf_low_parallax
      << " low-parallax |\n"
      << "| faults | " << c.imu_gaps << " IMU gaps (" << c.keyframes_deferred << " keyframes deferred), "
      << c.camera_blackouts << " camera blackouts, " << c.frozen_frames << " frozen camera frames, "
      << c.update_failures << " failed updates, " << c.covariance_resets << " filter resets |\n"
      << "| health | " << c.imu_out_of_range << " IMU and " << c.wheel_out_of_range
      << " wheel samples beyond their physical range dropped, " << c.gyro_spikes << " gyro spikes interpolated, "
      << c.estimate_jumps << " estimate jumps, "
      << c.rejection_streaks << " rejection streaks, "
      << c.divergence_recoveries << " divergence recoveries, " << c.xi_resets << " xi resets to the prior |\n\n";
  if (offset) {
    // The measurement is on the recorded stamps: it should equal the config's offset.
    out << "## Wheel-IMU time offset\n\n| | |\n| --- | --- |\n"
        << "| from the yaw rates (gyro vs wheels) | " << offset->measured_s << " s, correlation "
        << offset->correlation << (offset->reliable ? "" : " (not reliable: too little turning or agreement)")
        << " |\n| wheels.time_offset_s of the config | " << offset->configured_s << " s"
        << (offset->applied    ? ": the measurement was used instead (wheels.time_offset_from_data)"
            : offset->differs() ? ": **differs from the data by more than 0.05 s** (skidvio doctor explains)"
                                : "")
        << " |\n\n";
  }
  if (t_d.sigma_s > 0.0) {
    out << "## Camera-IMU time offset\n\n| | |\n| --- | --- |\n"
        << "| estimated t_d, beyond camera.time_offset_s (last keyframe) | " << 1e3 * t_d.t_d_s << " ms, sigma "
        << 1e3 * t_d.sigma_s << " ms |\n"
        << "| resets (beyond filter.camera_time_offset.max_abs_s) | " << c.camera_time_offset_resets << " |\n\n";
  }
  if (!s.events.empty()) {
    out << "## Events (first " << s.events.size() << ")\n\n";
    for (const HealthEvent& e : s.events) out << "- " << toSeconds(e.t_ns) << " s: " << e.what << "\n";
    out << "\n";
  }
  if (acc) {
    out << "## Accuracy against ground truth\n\n| | |\n| --- | --- |\n"
        << "| keyframes matched | " << acc->keyframes_matched << ", path " << acc->path_length_m << " m |\n"
        << "| ATE (pos-yaw aligned) | RMSE " << acc->ate_posyaw.translation_m.rmse << " m, max "
        << acc->ate_posyaw.translation_m.max << " m, rotation RMSE " << acc->ate_posyaw.rotation_deg.rmse << " deg |\n"
        << "| ATE (SE3 aligned) | RMSE " << acc->ate_se3.translation_m.rmse << " m |\n"
        << "| final drift (x, y, z; norm) | " << acc->final_drift.x() << ", " << acc->final_drift.y() << ", "
        << acc->final_drift.z() << "; " << acc->final_drift.norm() << " m ("
        << (acc->path_length_m > 0 ? 100.0 * acc->final_drift.norm() / acc->path_length_m : 0.0) << " %) |\n"
        << "| NEES position / orientation (expect 3) | " << acc->nees_position << " / " << acc->nees_orientation
        << " |\n";
    if (acc->xi) {
      const XiAccuracy& x = *acc->xi;
      out << "| xi RMSE [X_v, Y_l, Y_r, a_l, a_r] | " << x.rmse.transpose() << " |\n"
          << "| xi inside 3 sigma (fraction) | " << x.inside_3sigma.transpose() << " |\n"
          << "| xi inside 3 sigma after " << std::defaultfloat << x.settle_s << std::fixed
          << " s (fraction; nan: no keyframe after it) | " << x.inside_3sigma_after_settle.transpose() << " |\n";
    }
    out << "\n";
  }
  if (gps) {
    out << "## Against GPS (pos-yaw aligned, horizontal)\n\n"
        << "| trajectory | RMSE horizontal | path | GPS samples |\n| --- | --- | --- | --- |\n";
    for (const GpsScore* g : {&gps->estimate, &gps->wheel_gyro, &gps->wheels_only})
      out << "| " << g->name << " | " << g->rmse_horizontal_m << " m | " << g->path_m << " m | " << g->gps_samples
          << " |\n";
    out << "\nThe two dead-reckoning rows use the same wheel and IMU files, no filter: what skidvio adds.\n\n";
  }
  return out.str();
}

}  // namespace skidvio
