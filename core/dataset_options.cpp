#include "core/dataset_options.h"

namespace skidvio {

const EnumNames<TimestampPolicy>& timestampPolicyNames() {
  static const EnumNames<TimestampPolicy> names = {{"drop", TimestampPolicy::kDropAndWarn},
                                                   {"error", TimestampPolicy::kError}};
  return names;
}

void readDatasetOptions(ConfigReader& in, DatasetOptions& dataset) {
  in.readEnum("timestamp_policy", dataset.timestamp_policy, timestampPolicyNames());
}

void writeDatasetOptions(ConfigWriter& out, const DatasetOptions& dataset) {
  out.writeEnum("timestamp_policy", dataset.timestamp_policy, timestampPolicyNames(),
                "drop (count and warn) | error: a sample not after the previous one");
}

}  // namespace skidvio
