#pragma once
/// Where the executable finds the files shipped with skidvio.
#include <string>

namespace skidvio::cli {

/// config/<name> from $SKIDVIO_DATA_DIR, the working directory, an installed
/// tree (<prefix>/share/skidvio/config, `cmake --install`) or the source tree
/// the executable was built from, the first that has it. Throws InputError
/// when none does.
std::string shippedConfigPath(const std::string& name);

/// scripts/<name> found the same way; empty when it is not there.
std::string shippedScriptPath(const std::string& name);

}  // namespace skidvio::cli
