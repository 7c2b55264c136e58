// Fuzz target: xi.csv (with or without sigma columns) through XiReader
// (core/xi_file.h), whose sigmas are >= 0.
#include "core/error.h"
#include "core/xi_file.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = skidvio::fuzz::writeInputFile(data, size, "xi.csv");
  try {
    skidvio::XiReader reader(path);
    for (const skidvio::StampedXi& xi : reader.readAll())
      if (xi.sigma && !(xi.sigma->minCoeff() >= 0.0)) skidvio::fuzz::violated("xi sigmas are >= 0");
  } catch (const skidvio::InputError&) {
  }
  return 0;
}
