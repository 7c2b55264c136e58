#include "frontend/frontend_options.h"

#include <cmath>
#include <sstream>

namespace skidvio {

namespace {

// Ranges shared by the config reader and frontendOptionsProblem.
constexpr int kMaxFeatures = 10000;
constexpr int kMaxGridCells = 100;  // per side
constexpr int kMinKltWindow = 5;
constexpr int kMaxKltWindow = 101;
constexpr int kMaxPyramidLevels = 8;
constexpr int kMaxKltIterations = 1000;
constexpr int kMaxClaheTiles = 64;

std::string intRangeProblem(const char* name, int value, int lo, int hi) {
  if (value >= lo && value <= hi) return "";
  std::ostringstream out;
  out << "frontend " << name << " = " << value << " must be in [" << lo << ", " << hi << "]";
  return out.str();
}

std::string positiveProblem(const char* name, double value) {
  if (std::isfinite(value) && value > 0.0) return "";
  std::ostringstream out;
  out << "frontend " << name << " = " << value << " must be a positive number";
  return out.str();
}

std::string nonNegativeProblem(const char* name, double value) {
  if (std::isfinite(value) && value >= 0.0) return "";
  std::ostringstream out;
  out << "frontend " << name << " = " << value << " must be a non-negative number";
  return out.str();
}

const char* kOddWindowProblem = "must be odd (the window is centred on the feature)";
const char* kMinThresholdProblem = "must not exceed fast_threshold";

}  // namespace

const EnumNames<EqualizationMode>& equalizationModeNames() {
  static const EnumNames<EqualizationMode> names = {
      {"none", EqualizationMode::kNone}, {"global", EqualizationMode::kGlobal}, {"clahe", EqualizationMode::kClahe}};
  return names;
}

const EnumNames<OutlierRejectionModel>& outlierRejectionModelNames() {
  static const EnumNames<OutlierRejectionModel> names = {{"essential", OutlierRejectionModel::kEssential},
                                                         {"fundamental", OutlierRejectionModel::kFundamental},
                                                         {"none", OutlierRejectionModel::kNone}};
  return names;
}

std::string frontendOptionsProblem(const FrontendOptions& o) {
  const std::string problems[] = {
      intRangeProblem("num_features", o.num_features, 1, kMaxFeatures),
      intRangeProblem("fast_threshold", o.fast_threshold, 1, 255),
      intRangeProblem("fast_min_threshold", o.fast_min_threshold, 1, 255),
      o.fast_min_threshold > o.fast_threshold ? std::string("frontend fast_min_threshold ") + kMinThresholdProblem
                                              : std::string(),
      intRangeProblem("grid_rows", o.grid_rows, 1, kMaxGridCells),
      intRangeProblem("grid_cols", o.grid_cols, 1, kMaxGridCells),
      nonNegativeProblem("min_distance_px", o.min_distance_px),
      nonNegativeProblem("border_px", o.border_px),
      intRangeProblem("klt_window_px", o.klt_window_px, kMinKltWindow, kMaxKltWindow),
      o.klt_window_px % 2 == 0 ? std::string("frontend klt_window_px ") + kOddWindowProblem : std::string(),
      intRangeProblem("klt_pyramid_levels", o.klt_pyramid_levels, 0, kMaxPyramidLevels),
      intRangeProblem("klt_max_iterations", o.klt_max_iterations, 1, kMaxKltIterations),
      positiveProblem("klt_epsilon", o.klt_epsilon),
      positiveProblem("fb_threshold_px", o.fb_threshold_px),
      positiveProblem("ransac_threshold_px", o.ransac_threshold_px),
      (o.ransac_confidence > 0.0 && o.ransac_confidence < 1.0)
          ? std::string()
          : "frontend ransac_confidence = " + std::to_string(o.ransac_confidence) + " must be in (0, 1)",
      positiveProblem("clahe_clip_limit", o.clahe_clip_limit),
      intRangeProblem("clahe_tile_size", o.clahe_tile_size, 1, kMaxClaheTiles),
  };
  for (const std::string& p : problems)
    if (!p.empty()) return p;
  return "";
}

void readFrontendOptions(ConfigReader& in, FrontendOptions& o) {
  in.readInRange("num_features", o.num_features, 1, kMaxFeatures);
  in.readInRange("fast_threshold", o.fast_threshold, 1, 255);
  in.readInRange("fast_min_threshold", o.fast_min_threshold, 1, 255);
  if (o.fast_min_threshold > o.fast_threshold) {
    throw in.error(in.has("fast_min_threshold") ? "fast_min_threshold" : "fast_threshold",
                   std::string("fast_min_threshold (") + std::to_string(o.fast_min_threshold) + ") " +
                       kMinThresholdProblem + " (" + std::to_string(o.fast_threshold) + ")");
  }
  in.readInRange("grid_rows", o.grid_rows, 1, kMaxGridCells);
  in.readInRange("grid_cols", o.grid_cols, 1, kMaxGridCells);
  in.readNonNegative("min_distance_px", o.min_distance_px);
  in.readNonNegative("border_px", o.border_px);

  in.readInRange("klt_window_px", o.klt_window_px, kMinKltWindow, kMaxKltWindow);
  if (o.klt_window_px % 2 == 0) throw in.error("klt_window_px", kOddWindowProblem);
  in.readInRange("klt_pyramid_levels", o.klt_pyramid_levels, 0, kMaxPyramidLevels);
  in.readInRange("klt_max_iterations", o.klt_max_iterations, 1, kMaxKltIterations);
  in.readPositive("klt_epsilon", o.klt_epsilon);
  in.readPositive("fb_threshold_px", o.fb_threshold_px);
  in.read("klt_predict_rotation", o.klt_predict_rotation);

  in.readEnum("ransac_model", o.ransac_model, outlierRejectionModelNames());
  in.readPositive("ransac_threshold_px", o.ransac_threshold_px);
  in.readInRange("ransac_confidence", o.ransac_confidence, NumberRange{0.0, 1.0, false, false});

  in.readEnum("equalization", o.equalization, equalizationModeNames());
  in.readPositive("clahe_clip_limit", o.clahe_clip_limit);
  in.readInRange("clahe_tile_size", o.clahe_tile_size, 1, kMaxClaheTiles);
  in.read("mask_path", o.mask_path);
}

void writeFrontendOptions(ConfigWriter& out, const FrontendOptions& o) {
  out.write("num_features", o.num_features, "tracked + new features per keyframe");
  out.write("fast_threshold", o.fast_threshold, "grey levels");
  out.write("fast_min_threshold", o.fast_min_threshold, "grey levels, second pass when corners are scarce");
  out.write("grid_rows", o.grid_rows);
  out.write("grid_cols", o.grid_cols);
  out.write("min_distance_px", o.min_distance_px, "px");
  out.write("border_px", o.border_px, "px");
  out.write("klt_window_px", o.klt_window_px, "px, odd");
  out.write("klt_pyramid_levels", o.klt_pyramid_levels, "levels above the full image");
  out.write("klt_max_iterations", o.klt_max_iterations, "per level");
  out.write("klt_epsilon", o.klt_epsilon, "px");
  out.write("fb_threshold_px", o.fb_threshold_px, "px, forward-backward error");
  out.write("klt_predict_rotation", o.klt_predict_rotation, "initial flow from the gyro rotation");
  out.writeEnum("ransac_model", o.ransac_model, outlierRejectionModelNames(), "essential | fundamental | none");
  out.write("ransac_threshold_px", o.ransac_threshold_px, "px");
  out.write("ransac_confidence", o.ransac_confidence);
  out.writeEnum("equalization", o.equalization, equalizationModeNames(), "none | global | clahe");
  out.write("clahe_clip_limit", o.clahe_clip_limit);
  out.write("clahe_tile_size", o.clahe_tile_size, "tiles per side");
  out.write("mask_path", o.mask_path, "mask image path; empty: no mask");
}

}  // namespace skidvio
