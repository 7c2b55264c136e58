// The Estimator API from the installed library (docs/library.md): load a
// config, feed IMU and wheel samples in time order, read the pose at every
// keyframe and, between keyframes, at IMU rate.
//
//   estimator_api_example CONFIG DATASET OUT.tum
//
// CONFIG is a skidvio config (robot, and optionally filter: and frontend:
// sections, docs/config.md); DATASET a dataset folder whose imu0 and wheel0
// are read (wheel-inertial: the camera is not used here). OUT.tum gets the
// keyframe poses T_G_O, as `skidvio run --set filter.use_camera=false`
// writes them into trajectory.tum.
#include <iostream>
#include <limits>
#include <optional>

#include "core/config_file.h"
#include "core/dataset.h"
#include "core/error.h"
#include "core/tum_file.h"
#include "filter/estimator.h"
#include "filter/estimator_config.h"
#include "frontend/frontend_options.h"

using namespace skidvio;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: " << argv[0] << " CONFIG DATASET OUT.tum\n";
    return 2;
  }
  try {
    // The config as `skidvio run` reads it: robot and dataset, filter, frontend.
    SkidvioConfig base;
    EstimatorOptions options;
    FrontendOptions frontend;  // read so that a run config loads; not used here
    std::vector<ConfigSection> sections = configSections(base);
    sections.push_back(sectionOf("filter", options, readEstimatorOptions, writeEstimatorOptions));
    sections.push_back(sectionOf("frontend", frontend, readFrontendOptions, writeFrontendOptions));
    loadConfigSections(loadYamlFile(argv[1]), argv[1], {}, sections);
    applyRobotConfig(base.robot, options);
    options.use_camera = false;

    Estimator estimator(options, calibrationFromRobot(base.robot));
    const Dataset dataset(argv[2], base.dataset.timestamp_policy);
    ImuReader imu = dataset.openImu();
    WheelReader wheels = dataset.openWheels();
    TumWriter out(argv[3]);

    // Merge the two sorted streams by time, the IMU first at equal stamps;
    // wheel stamps onto the IMU's clock (wheels.time_offset_s).
    const TimeNs wheel_offset_ns = fromSeconds(base.robot.wheels.time_offset_s);
    std::optional<ImuSample> next_imu;
    std::optional<WheelSample> next_wheel;
    auto refill = [&] {
      ImuSample i;
      if (!next_imu && imu.next(i)) next_imu = i;
      WheelSample w;
      if (!next_wheel && wheels.next(w)) {
        w.t_ns += wheel_offset_ns;
        next_wheel = w;
      }
    };
    long keyframes = 0, imu_poses = 0;
    std::optional<StampedPose> latest;
    for (refill(); next_imu || next_wheel; refill()) {
      const TimeNs t_wheel = next_wheel ? next_wheel->t_ns : std::numeric_limits<TimeNs>::max();
      if (next_imu && next_imu->t_ns <= t_wheel) {
        estimator.addImu(*next_imu);
        next_imu.reset();
        // Between keyframes: the filter's prediction at this IMU sample.
        if (const std::optional<StampedPose> T_G_O = estimator.predictedPoseAtLatestImu()) {
          latest = *T_G_O;
          ++imu_poses;
        }
      } else {
        estimator.addWheel(*next_wheel);
        next_wheel.reset();
      }
      for (const KeyframeEstimate& e : estimator.takeEstimates()) {
        out.write({e.t_ns, e.T_G_O});
        ++keyframes;
      }
    }
    estimator.finish();
    for (const KeyframeEstimate& e : estimator.takeEstimates()) {
      out.write({e.t_ns, e.T_G_O});
      ++keyframes;
    }
    out.close();

    std::cout << keyframes << " keyframes, " << imu_poses << " IMU-rate poses";
    if (latest) std::cout << "; last pose at " << toSeconds(latest->t_ns) << " s: p_G_O " << latest->T.p.transpose();
    std::cout << "\n" << estimator.counters().imu_samples << " IMU and " << estimator.counters().wheel_samples
              << " wheel samples, " << estimator.events().size() << " health events\n";
    return keyframes > 0 ? 0 : 1;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}
