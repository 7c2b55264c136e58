#pragma once
/// Where the executable finds the files shipped with skidvio.
#include <string>

namespace skidvio::cli {

/// config/<name> from the working directory, else from the source tree the
/// executable was built in (build*/bin/skidvio -> ../../config/<name>).
/// Throws InputError when neither exists.
std::string shippedConfigPath(const std::string& name);

/// scripts/<name> found the same way; empty when it is not there.
std::string shippedScriptPath(const std::string& name);

}  // namespace skidvio::cli
