// Fuzz target: the bag-import YAML through loadBagImportOptions
// (tools/bag/bag_import_options.h).
#include "core/error.h"
#include "fuzz/fuzz_input.h"
#include "tools/bag/bag_import_options.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = skidvio::fuzz::writeInputFile(data, size, "bag_import.yaml");
  try {
    skidvio::bag::loadBagImportOptions(path.string());
  } catch (const skidvio::InputError&) {
  }
  return 0;
}
