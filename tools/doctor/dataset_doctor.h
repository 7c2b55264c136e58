#pragma once
/// `skidvio doctor`'s analysis (docs/doctor.md): every measurement of a
/// dataset against its config, each turned into a finding with a verdict
/// by the rules of docs/doctor.md "Verdicts", and the config patch that
/// follows from them.
#include <string>

#include "core/robot_config.h"
#include "frontend/frontend_options.h"
#include "tools/doctor/config_patch.h"
#include "tools/doctor/doctor_inputs.h"
#include "tools/doctor/doctor_report.h"
#include "tools/doctor/still_periods.h"

namespace skidvio {

/// What the doctor compares the data with.
struct DoctorConfig {
  RobotConfig robot;
  StillPeriodOptions still;  ///< the filter's still test (its zero-velocity window and thresholds)
  FrontendOptions frontend;
};

/// All findings and the patch. `dataset_name` and `config_name` are for the
/// report's header and the patch's comment.
DoctorReport diagnoseDataset(const DoctorInputs& inputs, const DoctorConfig& config, const std::string& dataset_name,
                             const std::string& config_name);

}  // namespace skidvio
