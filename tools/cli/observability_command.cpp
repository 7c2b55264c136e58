// skidvio observability --dataset DIR [--config FILE] [--window S] [--every S]
// [--min-excitation E]: the rank and the excitation (signal-to-noise energy of
// the least excited direction, filter/xi_observability.h) of the paper's
// observability matrix of xi (Sec. Observability, lemma 2) over a sliding
// window of the recorded motion, printed over time (DESIGN.md section 9). The
// noise densities are the config's (wheels, gyro).
// Wheel speeds come from wheel0; the yaw rate of O from the gyro (imu0,
// rotated into O through T_I_O); xi from truth/xi.csv when the dataset has
// it, else the config's prior.
#include <iomanip>
#include <iostream>

#include "core/config_file.h"
#include "core/dataset.h"
#include "filter/xi_observability.h"
#include "tools/cli/commands.h"

namespace skidvio::cli {
namespace {

struct ObservabilityArgs {
  std::string dataset, config;
  double window_s = 10.0, every_s = 1.0, min_excitation = 10.0;
};

int runObservability(const ObservabilityArgs& a) {
  const Dataset dataset(a.dataset);
  const std::string config_path = a.config.empty() ? (dataset.layout().root / "config.yaml").string() : a.config;
  const SkidvioConfig config = loadConfigFile(config_path);
  const Mat3 R_O_I = config.robot.T_I_O.R.transpose();

  ImuReader imu = dataset.openImu();
  WheelReader wheels = dataset.openWheels();
  std::optional<XiReader> xi_truth;
  if (dataset.has(DatasetFile::kXiTruth)) xi_truth.emplace(dataset.openXiTruth());
  Xi xi = config.robot.kinematics.xi_prior;
  StampedXi next_xi;
  bool has_next_xi = xi_truth && xi_truth->next(next_xi);

  const XiObservabilityNoise noise{config.robot.wheels.speed_noise_density, config.robot.imu.gyroscope_noise_density};
  XiObservabilityWindow window(a.window_s, a.min_excitation, noise);
  ImuSample s_imu;
  bool has_imu = imu.next(s_imu);
  double w_z = 0.0;
  TimeNs next_print = -1;
  std::cout << "# xi from " << (xi_truth ? "truth/xi.csv" : config_path) << ", window " << a.window_s
            << " s, min excitation " << a.min_excitation << "\n"
            << "# t [s]   rank  excitation  degenerate\n";
  WheelSample w;
  while (wheels.next(w)) {
    while (has_imu && s_imu.t_ns <= w.t_ns) {  // latest gyro at the wheel time
      w_z = (R_O_I * s_imu.w_m).z();
      has_imu = imu.next(s_imu);
    }
    while (has_next_xi && next_xi.t_ns <= w.t_ns) {
      xi = next_xi.xi;
      has_next_xi = xi_truth->next(next_xi);
    }
    window.add(w.t_ns, xi, w.v_left, w.v_right, w_z);
    if (next_print < 0) next_print = w.t_ns + fromSeconds(a.window_s);
    if (w.t_ns >= next_print) {
      const XiObservability o = window.evaluate();
      std::cout << std::fixed << std::setprecision(2) << std::setw(8) << toSeconds(w.t_ns) << "   " << o.rank
                << "     " << std::scientific << std::setprecision(3) << o.excitation << "   "
                << (o.degenerate ? "yes" : "no") << "\n";
      next_print += fromSeconds(a.every_s);
    }
  }
  return 0;
}

}  // namespace

void addObservabilityCommand(CLI::App& app, Commands& commands) {
  auto args = std::make_shared<ObservabilityArgs>();
  CLI::App* sub = app.add_subcommand(
      "observability", "Rank and conditioning of the paper's observability matrix of xi over a dataset");
  sub->add_option("--dataset", args->dataset, "dataset folder")->required();
  sub->add_option("--config", args->config, "robot config (default: the dataset's config.yaml)");
  sub->add_option("--window", args->window_s, "sliding window, s (default 10)");
  sub->add_option("--every", args->every_s, "print interval, s (default 1)");
  sub->add_option("--min-excitation", args->min_excitation,
                  "signal-to-noise energy below which a direction counts as unobservable (default 10)");
  commands.push_back({sub, [args] { return runObservability(*args); }});
}

}  // namespace skidvio::cli
