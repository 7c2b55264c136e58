// Fuzz target: a camera image file through loadGreyImage
// (frontend/image_loader.h), the path every cam0 image of a run takes; a
// loaded image is 8-bit grey.
#include "core/error.h"
#include "frontend/image_loader.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = skidvio::fuzz::writeInputFile(data, size, "image.png");
  try {
    const cv::Mat grey = skidvio::loadGreyImage(path.string());
    if (grey.empty() || grey.type() != CV_8UC1) skidvio::fuzz::violated("a loaded image is 8-bit grey");
  } catch (const skidvio::InputError&) {
  }
  return 0;
}
