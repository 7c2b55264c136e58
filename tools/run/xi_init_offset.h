#pragma once
/// The `--xi-init-offset dXv,dYl,dYr,dal,dar` option of `skidvio run` and
/// `skidvio montecarlo`: an offset added to the configured xi prior mean
/// (filter.kinematics.xi_prior), to test convergence from a bad start (the
/// paper's dX_v=0.08 m, dY_l=0.14 m, dY_r=-0.10 m, dalpha_l=dalpha_r=0.2).
#include <string>

#include "core/types.h"
#include "tools/run/run_config.h"

namespace skidvio {

/// Parses exactly five comma-separated finite numbers, in xi order
/// [X_v (m), Y_l (m), Y_r (m), alpha_l, alpha_r]. Throws InputError
/// "--xi-init-offset: expected 5 comma-separated numbers, got '...'" otherwise.
Vec5 parseXiInitOffset(const std::string& text);

/// Adds `offset` to the filter's xi prior mean and to the robot section's
/// kinematics.xi_prior, so that config_used.yaml records the prior the run
/// used (`run --config config_used.yaml` repeats it). The ordinary modes do
/// not use the prior. Throws InputError naming --xi-init-offset when the
/// prior plus a non-zero offset is unusable (xiProblem, e.g. Y_l <= Y_r).
void applyXiInitOffset(const Vec5& offset, RunConfig& config);

}  // namespace skidvio
