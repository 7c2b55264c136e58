#pragma once
/// How datasets are read (config section `dataset:`, docs/config.md).
#include "core/config_reader.h"
#include "core/timestamp_policy.h"

namespace skidvio {

struct DatasetOptions {
  /// What to do with a sample whose timestamp is not after the previous one.
  TimestampPolicy timestamp_policy = TimestampPolicy::kDropAndWarn;
};

/// Names of TimestampPolicy in config files: drop, error.
const EnumNames<TimestampPolicy>& timestampPolicyNames();

void readDatasetOptions(ConfigReader& in, DatasetOptions& dataset);
void writeDatasetOptions(ConfigWriter& out, const DatasetOptions& dataset);

}  // namespace skidvio
