#pragma once
/// The `ba:` section of a config file (docs/config.md "ba") and the top-level
/// `estimator:` key that chooses between the filter and the BA.
#include "core/config_reader.h"
#include "tools/ba/ba_options.h"

namespace skidvio {

enum class EstimatorKind { kFilter, kBa };

/// filter | ba.
const EnumNames<EstimatorKind>& estimatorKindNames();
/// none | huber | cauchy.
const EnumNames<ba::RobustLoss>& robustLossNames();

void readBaOptions(ConfigReader& in, ba::BaOptions& options);
void writeBaOptions(ConfigWriter& out, const ba::BaOptions& options);

}  // namespace skidvio
