#include "tools/run/variant_run.h"

#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <utility>

#include "core/dataset.h"
#include "core/error.h"
#include "core/text_file.h"
#include "tools/eval/evaluation_report_format.h"
#include "tools/run/keyframe_cost.h"
#include "tools/run/run_outputs.h"
#include "tools/run/run_report.h"
#include "tools/run/xi_init_offset.h"

namespace skidvio {

Variant builtinVariant(const std::string& name) {
  // "ba-<filter variant>": the same with the BA (docs/ba.md).
  static const std::string kBaPrefix = "ba-";
  if (name.rfind(kBaPrefix, 0) == 0 && name.size() > kBaPrefix.size()) {
    Variant v = builtinVariant(name.substr(kBaPrefix.size()));
    v.name = name;
    v.overrides.push_back("estimator=ba");
    return v;
  }
  static const std::map<std::string, std::vector<std::string>> kVariants = {
      {"xi", {"filter.mode=xi"}},
      {"ordinary", {"filter.mode=ordinary"}},
      {"ordinary-b", {"filter.mode=ordinary-b"}},
      {"no-manifold", {"filter.manifold.enabled=false"}},
      {"no-wheels", {"filter.use_wheels=false"}},
      {"no-camera", {"filter.use_camera=false"}},
      {"no-zupt", {"filter.use_zupt=false"}},
  };
  const auto it = kVariants.find(name);
  if (it == kVariants.end()) {
    std::string valid;
    for (const auto& [n, o] : kVariants) valid += (valid.empty() ? "" : ", ") + n;
    throw InputError("--variants", "unknown variant '" + name + "' (valid: " + valid +
                                       ", and each of them with the BA as ba-<name>)");
  }
  return {name, it->second};
}

std::string datasetName(const std::filesystem::path& dataset) {
  return (dataset.has_filename() ? dataset : dataset.parent_path()).filename().string();
}

VariantResult runIntoFolder(const std::filesystem::path& dataset, const RunConfig& config, CameraSource source,
                            const std::filesystem::path& out_dir,
                            const std::function<void(const RunProgress&)>& on_progress, double progress_interval_s,
                            bool imu_rate_trajectory, const std::function<bool()>& should_stop) {
  const Dataset checked(dataset, config.base.dataset.timestamp_policy);  // a missing folder or file throws before any output exists
  // One folder, one run: the files of an earlier run into it go first, and
  // INCOMPLETE stays until every output of this one is written, so an
  // interrupted or failed run never looks like a finished one.
  for (const char* name : kRunOutputFiles) std::filesystem::remove(out_dir / name);
  std::filesystem::create_directories(out_dir);
  writeTextFile(out_dir / kIncompleteMarker,
                "skidvio run: started, not finished (interrupted or failed); the files here are partial\n");
  RunOutputs outputs(out_dir, imu_rate_trajectory, imuRateHoldS(config.filter.camera_time_offset));
  RunConfig effective = config;  // runConfigToYaml binds the sections to a mutable config
  // config_used.yaml says what ran: without a camera feed (`--camera none`,
  // or none in the dataset) the estimator runs with use_camera off.
  if (resolveCameraSource(checked, source, config) == CameraSource::kNone) effective.filter.use_camera = false;
  std::optional<WheelTimeOffset> offset_from_data;
  if (config.filter.use_wheels && config.base.robot.wheels.time_offset_from_data) {
    // The files streamed once more before the run (only the yaw rates' grids
    // are held). Used only where it clearly differs from the config
    // (WheelTimeOffset::differs).
    offset_from_data = measureWheelTimeOffset(checked, config);
    if (offset_from_data && offset_from_data->differs()) {
      offset_from_data->applied = true;
      effective.base.robot.wheels.time_offset_s = offset_from_data->measured_s;
    }
  }
  writeTextFile(out_dir / "config_used.yaml", runConfigToYaml(effective));
  RunCallbacks callbacks;
  callbacks.on_keyframe = [&](const KeyframeEstimate& e) { outputs.write(e); };
  if (imu_rate_trajectory) callbacks.on_imu_pose = [&](const StampedPose& T_G_O) { outputs.writeImuPose(T_G_O); };
  callbacks.on_progress = on_progress;
  callbacks.progress_interval_s = progress_interval_s;
  callbacks.should_stop = should_stop;
  VariantResult r;
  r.dataset = datasetName(dataset);
  r.out_dir = out_dir;
  r.summary = runDataset(dataset.string(), effective, source, callbacks);
  ProcessMemory memory;
  memory.end_of_data_mb = residentMegabytes();
  outputs.close();
  // The evaluation reads the estimate back from the closed files: the run
  // kept nothing per keyframe (docs/library.md "Memory").
  std::optional<RunEstimate> estimate;
  if (outputs.keyframes() > 0) estimate = readRunEstimate(out_dir);
  // The end-of-run checks stream the motion files: nothing at IMU rate is held.
  if (checked.has(DatasetFile::kGps) && estimate)
    r.gps = compareWithGps(estimate->poses, checked.openGps().readAll(), checked, effective);
  if (offset_from_data) {
    r.wheel_time_offset = offset_from_data;
  } else if (config.filter.use_wheels) {
    r.wheel_time_offset = measureWheelTimeOffset(checked, config);
  }
  if (estimate) r.accuracy = evaluateRun(std::move(*estimate), dataset.string());
  const KeyframeCost cost = outputs.keyframes() > 0 ? readKeyframeCost(out_dir / "timing.csv") : KeyframeCost{};
  r.keyframe_ms_median = cost.median_ms;
  r.keyframe_ms_p99 = cost.p99_ms;
  memory.peak_mb = peakResidentMegabytes();
  r.report_markdown = runReportMarkdown(r.summary, cost, outputs.lastCameraTimeOffset(), r.accuracy, memory, r.gps,
                                        r.wheel_time_offset);
  writeTextFile(out_dir / "report.md", r.report_markdown);
  if (r.accuracy) writeTextFile(out_dir / "report.json", evaluationReportJson(r.accuracy->report));
  if (r.gps) writeTextFile(out_dir / "gps_comparison.json", gpsComparisonJson(*r.gps));
  if (r.summary.interrupted)
    writeTextFile(out_dir / kInterruptedMarker, "skidvio run: interrupted after " +
                                                    std::to_string(r.summary.data_duration_s) +
                                                    " s of data; the files are consistent but partial\n");
  std::filesystem::remove(out_dir / kIncompleteMarker);
  return r;
}

VariantResult runVariant(const std::filesystem::path& dataset, const std::string& config_path, const Variant& variant,
                         const std::filesystem::path& out_dir) {
  RunConfig config =
      loadRunConfig(config_path.empty() ? (dataset / "config.yaml").string() : config_path, variant.overrides);
  applyXiInitOffset(variant.xi_init_offset, config);
  VariantResult r = runIntoFolder(dataset, config, CameraSource::kAuto, out_dir);
  r.variant = variant.name;
  return r;
}

std::string driftTableMarkdown(const std::vector<VariantResult>& results, const std::vector<std::string>& variants) {
  // Rows: datasets in first-seen order; columns: variants.
  std::vector<std::string> datasets;
  std::map<std::pair<std::string, std::string>, const VariantResult*> cell;
  for (const VariantResult& r : results) {
    if (std::find(datasets.begin(), datasets.end(), r.dataset) == datasets.end()) datasets.push_back(r.dataset);
    cell[{r.dataset, r.variant}] = &r;
  }
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << "Final drift (m), as the paper's Table 'final drift':\n\n| sequence | length (m) |";
  for (const std::string& v : variants) out << " " << v << " norm | x | y | z |";
  out << "\n| --- | --- |";
  for (std::size_t i = 0; i < variants.size(); ++i) out << " --- | --- | --- | --- |";
  out << "\n";
  bool any_gps = false;
  for (const std::string& d : datasets) {
    double length = 0.0;
    for (const std::string& v : variants) {
      const auto it = cell.find({d, v});
      if (length == 0.0 && it != cell.end() && it->second->accuracy) length = it->second->accuracy->path_length_m;
    }
    out << "| " << d << " | " << std::setprecision(1) << length << std::setprecision(3) << " |";
    for (const std::string& v : variants) {
      const auto it = cell.find({d, v});
      if (it == cell.end() || !it->second->accuracy) {
        out << " - | - | - | - |";
        continue;
      }
      const Vec3& f = it->second->accuracy->final_drift;
      out << " " << f.norm() << " | " << f.x() << " | " << f.y() << " | " << f.z() << " |";
      any_gps |= it->second->accuracy->report.gps.has_value();
    }
    out << "\n";
  }
  if (any_gps) {
    out << "\nRMSE against GPS (m, pos-yaw aligned), as the paper's second table:\n\n| sequence |";
    for (const std::string& v : variants) out << " " << v << " horizontal | x | y | z |";
    out << "\n| --- |";
    for (std::size_t i = 0; i < variants.size(); ++i) out << " --- | --- | --- | --- |";
    out << "\n";
    for (const std::string& d : datasets) {
      out << "| " << d << " |";
      for (const std::string& v : variants) {
        const auto it = cell.find({d, v});
        if (it == cell.end() || !it->second->accuracy || !it->second->accuracy->report.gps) {
          out << " - | - | - | - |";
          continue;
        }
        const GpsError& g = *it->second->accuracy->report.gps;
        out << " " << g.rmse_horizontal << " | " << g.rmse_xyz.x() << " | " << g.rmse_xyz.y() << " | "
            << g.rmse_xyz.z() << " |";
      }
      out << "\n";
    }
  }
  return out.str();
}

std::string resultsCsv(const std::vector<VariantResult>& results) {
  std::ostringstream out;
  out << std::setprecision(9)
      << "dataset,variant,length_m,drift_norm_m,drift_x_m,drift_y_m,drift_z_m,ate_posyaw_rmse_m,nees_position,"
         "nees_orientation,gps_rmse_horizontal_m,cpu_s,keyframe_ms_median,keyframe_ms_p99\n";
  for (const VariantResult& r : results) {
    out << r.dataset << "," << r.variant << ",";
    if (r.accuracy) {
      const RunAccuracy& a = *r.accuracy;
      out << a.path_length_m << "," << a.final_drift.norm() << "," << a.final_drift.x() << "," << a.final_drift.y()
          << "," << a.final_drift.z() << "," << a.ate_posyaw.translation_m.rmse << "," << a.nees_position << ","
          << a.nees_orientation << "," << (a.report.gps ? std::to_string(a.report.gps->rmse_horizontal) : "");
    } else {
      out << ",,,,,,,,";
    }
    out << "," << r.summary.cpu_s << "," << r.keyframe_ms_median << "," << r.keyframe_ms_p99 << "\n";
  }
  return out.str();
}

}  // namespace skidvio
