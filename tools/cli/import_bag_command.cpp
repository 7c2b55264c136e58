// skidvio import-bag BAG --out DIR [--list] [--config robot.yaml]
// [--import-config bag_import.yaml] [topic and conversion flags]: convert a
// ROS1 bag into a dataset folder (docs/bag_import.md). Built with the bag
// library only when Debian's ROS1 bag packages were found (tools/bag);
// otherwise the command says what to install and exits 2.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "core/config_file.h"
#include "core/dataset.h"
#include "core/error.h"
#include "tools/cli/commands.h"
#include "tools/run/run_config.h"
#include "tools/run/staged_folder.h"
#include "tools/run/variant_run.h"

#ifdef SKIDVIO_HAVE_ROSBAG
#include "tools/bag/bag_import_options.h"
#include "tools/bag/bag_importer.h"
#include "tools/bag/bag_topics.h"
#endif

namespace skidvio::cli {

namespace {

struct ImportBagArgs {
  std::string bag;
  std::string out;
  bool list = false;
  bool force = false;
  std::string config;
  std::string import_config;
  std::string imu, wheels, camera, gps;
  std::string left_joints, right_joints;
  double wheel_radius = 0.0;
  double effective_track_width = 0.0;
  double track_width_multiplier = 0.0;
  std::string imu_frame;
  std::vector<double> imu_rotation;
  std::string stamp;
};

#ifdef SKIDVIO_HAVE_ROSBAG

double seconds(TimeNs t) { return toSeconds(t); }

int listTopics(const ImportBagArgs& a, const bag::BagImportOptions& options) {
  const std::vector<bag::TopicInfo> topics = bag::listBagTopics(a.bag);
  bag::TopicSelection chosen;
  std::string problem;
  try {
    chosen = bag::selectTopics(topics, options.topics, a.bag);
  } catch (const InputError& e) {
    problem = e.problem();
  }
  auto streamOf = [&](const std::string& topic) -> std::string {
    if (topic == chosen.imu) return "imu0";
    if (topic == chosen.wheels) return "wheel0";
    if (topic == chosen.camera) return "cam0";
    if (topic == chosen.gps) return "gps0";
    return "";
  };
  std::cout << std::left << std::setw(40) << "topic" << std::setw(30) << "type" << std::right << std::setw(9)
            << "messages" << std::setw(10) << "rate Hz" << "  stream\n";
  for (const bag::TopicInfo& t : topics) {
    const double span = seconds(t.last_ns - t.first_ns);
    const double rate = (t.messages > 1 && span > 0) ? static_cast<double>(t.messages - 1) / span : 0.0;
    std::cout << std::left << std::setw(40) << t.topic << std::setw(30) << t.type << std::right << std::setw(9)
              << t.messages << std::setw(10) << std::fixed << std::setprecision(1) << rate << "  " << streamOf(t.topic)
              << "\n";
  }
  if (!problem.empty()) {
    std::cout << "selection: " << problem << "\n";
    return 2;
  }
  return 0;
}

int runImportBag(const ImportBagArgs& a) {
  bag::BagImportOptions options;
  if (!a.import_config.empty()) options = bag::loadBagImportOptions(a.import_config);
  if (!a.imu.empty()) options.topics.imu = a.imu;
  if (!a.wheels.empty()) options.topics.wheels = a.wheels;
  if (!a.camera.empty()) options.topics.camera = a.camera;
  if (!a.gps.empty()) options.topics.gps = a.gps;
  if (!a.left_joints.empty()) options.left_joints = bag::splitNames(a.left_joints);
  if (!a.right_joints.empty()) options.right_joints = bag::splitNames(a.right_joints);
  if (a.wheel_radius > 0) options.wheel_radius = a.wheel_radius;
  if (a.effective_track_width > 0) options.effective_track_width = a.effective_track_width;
  if (a.track_width_multiplier > 0) options.track_width_multiplier = a.track_width_multiplier;
  if (!a.imu_frame.empty()) options.imu_frame_id = a.imu_frame;
  if (!a.imu_rotation.empty()) {
    Mat3 R;
    for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = a.imu_rotation[static_cast<std::size_t>(i)];
    try {
      options.R_I_M = bag::checkedRotation(R);
    } catch (const std::invalid_argument& e) {
      throw InputError("--imu-rotation", e.what());
    }
    options.has_R_I_M = true;
  }
  if (a.stamp == "bag") options.stamp = bag::StampSource::kBag;
  // The run config a user runs with (filter: and frontend: included), not only its robot part.
  if (!a.config.empty()) bag::applyRobotConfig(loadRunConfig(a.config).base.robot, options);

  if (a.list) return listTopics(a, options);
  if (a.out.empty()) throw InputError("--out", "give the output dataset folder (or --list to only list the topics)");
  const std::filesystem::path out(a.out);
  if (std::filesystem::exists(out) && !std::filesystem::is_empty(out)) {
    if (!a.force) throw InputError(out.string(), "output folder exists and is not empty (use --force to replace it)");
    // --force deletes the folder: only one that an import wrote, never a
    // home or project folder given as --out by mistake.
    const DatasetLayout earlier(out);
    if (!std::filesystem::exists(earlier.path(DatasetFile::kImu)) &&
        !std::filesystem::exists(earlier.path(DatasetFile::kWheels)) &&
        !std::filesystem::exists(out / kIncompleteMarker))
      throw InputError(out.string(), std::string("is not a dataset folder (no ") + datasetFileName(DatasetFile::kImu) + ", " +
                                         datasetFileName(DatasetFile::kWheels) + " or " + kIncompleteMarker +
                                         "); --force replaces only an earlier dataset: remove it yourself or choose "
                                         "another --out");
  }

  std::cerr << "import-bag: reading " << a.bag << "\n";
  // Written beside `out` and renamed into place when complete: a damaged bag
  // leaves `out` as it was, and --force leaves no file of an earlier import
  // (e.g. cam0/ of a bag that had a camera) beside the new one's.
  StagedFolder staged(out, "skidvio import-bag: into " + out.string() +
                               ", started, not finished (the process died); the files here are partial\n");
  const bag::BagImportReport report = bag::importBag(a.bag, options, staged.path());
  staged.commit();
  std::cout << "dataset  " << out.string() << "\n";
  for (const bag::StreamReport& s : report.streams) {
    std::cout << std::left << std::setw(7) << s.stream << std::right << "  " << s.topic << " (" << s.type << ")\n"
              << "         " << s.written << " written of " << s.messages << " messages";
    if (s.skipped) std::cout << ", " << s.skipped << " skipped";
    if (s.duplicates) std::cout << ", " << s.duplicates << " duplicate stamps dropped";
    if (s.out_of_order) std::cout << ", " << s.out_of_order << " out of order (sorted)";
    if (s.bag_time_stamps) std::cout << ", " << s.bag_time_stamps << " stamped with bag time (zero header stamp)";
    std::cout << "\n";
    if (s.written > 0)
      std::cout << std::fixed << std::setprecision(3) << "         " << seconds(s.first_ns) << " .. "
                << seconds(s.last_ns) << " s, largest gap " << seconds(s.largest_gap_ns) << " s\n";
    for (const std::string& note : s.notes) std::cout << "         " << note << "\n";
  }
  if (report.has_gps_origin)
    std::cout << std::setprecision(9) << "gps0 origin (ENU about the first fix): lat " << report.origin_lat_deg
              << " deg, lon " << report.origin_lon_deg << " deg, height " << std::setprecision(3)
              << report.origin_height_m << " m (WGS84)\n";
  return 0;
}

#endif

}  // namespace

void addImportBagCommand(CLI::App& app, Commands& commands) {
  CLI::App* sub = app.add_subcommand("import-bag", "Convert a ROS1 bag into a dataset folder (docs/bag_import.md)");
  auto a = std::make_shared<ImportBagArgs>();
  sub->add_option("BAG", a->bag, "ROS1 bag file (.bag; uncompressed, bz2 or lz4)")->required();
  sub->add_option("--out", a->out, "output dataset folder (DESIGN.md section 10)");
  sub->add_flag("--list", a->list, "only list the bag's topics and which stream each would feed");
  sub->add_flag("--force", a->force, "replace a non-empty output folder (everything in it)");
  sub->add_option("--config", a->config, "robot config (kinematics.wheel_radius and track_width), e.g. config/jackal.yaml");
  sub->add_option("--import-config", a->import_config,
                  "bag-import YAML (topics, imu, wheels, time), e.g. config/bag_import/jackal.yaml");
  sub->add_option("--imu", a->imu, "sensor_msgs/Imu topic (default: detected by type)");
  sub->add_option("--wheels", a->wheels, "sensor_msgs/JointState or nav_msgs/Odometry topic (default: detected)");
  sub->add_option("--camera", a->camera, "sensor_msgs/Image or CompressedImage topic, or 'none' (default: detected)");
  sub->add_option("--gps", a->gps, "sensor_msgs/NavSatFix topic, or 'none' (default: detected)");
  sub->add_option("--left-joints", a->left_joints, "left wheel joints, comma separated (default: names with 'left')");
  sub->add_option("--right-joints", a->right_joints, "right wheel joints, comma separated (default: names with 'right')");
  sub->add_option("--wheel-radius", a->wheel_radius, "m, for JointState wheels (default: the robot config's)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--effective-track-width", a->effective_track_width,
                  "m, b_eff of the controller, for Odometry wheels")
      ->check(CLI::PositiveNumber);
  sub->add_option("--track-width-multiplier", a->track_width_multiplier,
                  "b_eff = this * kinematics.track_width (diff_drive_controller's wheel_separation_multiplier)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--imu-frame", a->imu_frame, "frame_id of the config's IMU frame I; other frames are rotated");
  sub->add_option("--imu-rotation", a->imu_rotation, "R_I_M, 9 numbers row-major: w_I = R_I_M w_M")
      ->expected(9)
      ->delimiter(',');
  sub->add_option("--stamp", a->stamp, "header (default; bag time when the stamp is zero) or bag")
      ->check(CLI::IsMember({"header", "bag"}));
  commands.push_back({sub, [a]() {
#ifdef SKIDVIO_HAVE_ROSBAG
                        return runImportBag(*a);
#else
                        return rosbagSupportMissing("import-bag");
#endif
                      }});
}

}  // namespace skidvio::cli
