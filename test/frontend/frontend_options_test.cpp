#include <catch2/catch.hpp>

#include <string>

#include "core/config_reader.h"
#include "core/error.h"
#include "frontend/frontend_options.h"

using namespace skidvio;

namespace {

FrontendOptions readText(const std::string& yaml) {
  ConfigReader root(YAML::Load(yaml), "frontend.yaml");
  ConfigReader in = root.child("frontend");
  FrontendOptions options;
  readFrontendOptions(in, options);
  root.finish();
  return options;
}

std::string errorOf(const std::string& yaml) {
  try {
    readText(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("FrontendOptions: defaults are valid and kept when keys are absent", "[frontend]") {
  const FrontendOptions defaults;
  CHECK(frontendOptionsProblem(defaults).empty());
  CHECK(defaults.num_features == 150);
  const FrontendOptions read = readText("frontend: {}\n");
  CHECK(read.num_features == defaults.num_features);
  CHECK(read.ransac_model == OutlierRejectionModel::kEssential);
  CHECK(read.equalization == EqualizationMode::kNone);
  CHECK(read.mask_path.empty());
}

TEST_CASE("FrontendOptions: values are read and written back", "[frontend]") {
  const FrontendOptions o = readText(
      "frontend:\n"
      "  num_features: 200\n"
      "  fast_threshold: 30\n"
      "  fast_min_threshold: 10\n"
      "  grid_rows: 4\n"
      "  grid_cols: 6\n"
      "  min_distance_px: 12.5\n"
      "  border_px: 5\n"
      "  klt_window_px: 15\n"
      "  klt_pyramid_levels: 3\n"
      "  klt_max_iterations: 20\n"
      "  klt_epsilon: 0.03\n"
      "  fb_threshold_px: 0.8\n"
      "  klt_predict_rotation: false\n"
      "  ransac_model: fundamental\n"
      "  ransac_threshold_px: 1.5\n"
      "  ransac_confidence: 0.99\n"
      "  equalization: clahe\n"
      "  clahe_clip_limit: 2.0\n"
      "  clahe_tile_size: 6\n"
      "  mask_path: masks/body.png\n");
  CHECK(o.num_features == 200);
  CHECK(o.fast_threshold == 30);
  CHECK(o.fast_min_threshold == 10);
  CHECK(o.grid_rows == 4);
  CHECK(o.grid_cols == 6);
  CHECK(o.min_distance_px == 12.5);
  CHECK(o.border_px == 5.0);
  CHECK(o.klt_window_px == 15);
  CHECK(o.klt_pyramid_levels == 3);
  CHECK(o.klt_max_iterations == 20);
  CHECK(o.klt_epsilon == 0.03);
  CHECK(o.fb_threshold_px == 0.8);
  CHECK(!o.klt_predict_rotation);
  CHECK(o.ransac_model == OutlierRejectionModel::kFundamental);
  CHECK(o.ransac_threshold_px == 1.5);
  CHECK(o.ransac_confidence == 0.99);
  CHECK(o.equalization == EqualizationMode::kClahe);
  CHECK(o.clahe_clip_limit == 2.0);
  CHECK(o.clahe_tile_size == 6);
  CHECK(o.mask_path == "masks/body.png");

  // Written back, the text reads to the same values.
  ConfigWriter out;
  out.beginSection("frontend");
  writeFrontendOptions(out, o);
  out.endSection();
  const FrontendOptions again = readText(out.str());
  CHECK(again.num_features == o.num_features);
  CHECK(again.fast_min_threshold == o.fast_min_threshold);
  CHECK(again.min_distance_px == o.min_distance_px);
  CHECK(again.klt_epsilon == o.klt_epsilon);
  CHECK(again.ransac_model == o.ransac_model);
  CHECK(again.ransac_confidence == o.ransac_confidence);
  CHECK(again.equalization == o.equalization);
  CHECK(again.clahe_tile_size == o.clahe_tile_size);
  CHECK(again.mask_path == o.mask_path);
}

TEST_CASE("FrontendOptions: bad values name the key and the file", "[frontend]") {
  std::string e = errorOf("frontend:\n  equalization: histogram\n");
  CHECK(e.find("frontend.yaml:2") != std::string::npos);
  CHECK(e.find("frontend.equalization") != std::string::npos);
  CHECK(e.find("clahe") != std::string::npos);  // lists the valid names

  e = errorOf("frontend:\n  klt_window_px: 20\n");
  CHECK(e.find("frontend.klt_window_px") != std::string::npos);
  CHECK(e.find("odd") != std::string::npos);

  e = errorOf("frontend:\n  fast_threshold: 10\n  fast_min_threshold: 12\n");
  CHECK(e.find("frontend.fast_min_threshold") != std::string::npos);

  CHECK(errorOf("frontend:\n  num_features: 0\n").find("frontend.num_features") != std::string::npos);
  CHECK(errorOf("frontend:\n  ransac_confidence: 1.0\n").find("ransac_confidence") != std::string::npos);
  CHECK(errorOf("frontend:\n  fb_threshold_px: -1\n").find("fb_threshold_px") != std::string::npos);
  CHECK(errorOf("frontend:\n  num_features: many\n").find("num_features") != std::string::npos);
  CHECK(errorOf("frontend:\n  num_featres: 100\n").find("num_featres") != std::string::npos);  // typo

  FrontendOptions o;
  o.klt_window_px = 4;
  CHECK(frontendOptionsProblem(o).find("klt_window_px") != std::string::npos);
  o = FrontendOptions{};
  o.ransac_confidence = 0.0;
  CHECK(frontendOptionsProblem(o).find("ransac_confidence") != std::string::npos);
}
