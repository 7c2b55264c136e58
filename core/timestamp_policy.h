#pragma once
/// What a reader does with a sample whose timestamp is not strictly after the
/// previous one (duplicated or out of order).
namespace skidvio {

enum class TimestampPolicy {
  kError,        ///< throw InputError naming file and line
  kDropAndWarn,  ///< drop the sample, count it, keep the first warnings (default; never silent)
};

}  // namespace skidvio
