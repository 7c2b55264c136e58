#pragma once
/// Options of the visual frontend (docs/frontend.md lists every key with its
/// unit, default and range). Defaults suit a 640x400 camera at keyframe rate
/// (0.2 m / 3 deg apart, DESIGN.md section 5).
#include <string>

#include "core/config_reader.h"

namespace skidvio {

/// Histogram equalization applied to each image after decoding.
enum class EqualizationMode {
  kNone,    ///< the image as decoded
  kGlobal,  ///< cv::equalizeHist over the whole image
  kClahe,   ///< contrast-limited adaptive equalization (cv::CLAHE)
};

/// Geometric model whose RANSAC fit rejects outlier tracks.
enum class OutlierRejectionModel {
  kNone,         ///< keep every track that passes the KLT checks
  kEssential,    ///< 5-point essential matrix on undistorted normalized coordinates
  kFundamental,  ///< 8-point fundamental matrix on undistorted normalized coordinates
};

struct FrontendOptions {
  // --- detection (grid_detector.h) ---
  int num_features = 150;        ///< features kept per frame: tracks plus new detections
  int fast_threshold = 20;       ///< FAST intensity threshold, grey levels [1, 255]
  /// When the first pass finds too few corners, FAST runs again with this
  /// (lower) threshold; equal to fast_threshold disables the second pass.
  int fast_min_threshold = 8;
  int grid_rows = 5;             ///< detection grid; each cell holds at most
  int grid_cols = 8;             ///< ceil(num_features / (rows * cols)) features
  double min_distance_px = 15.0; ///< px, least distance between any two features
  double border_px = 8.0;        ///< px, features closer than this to the image edge are dropped

  // --- tracking (klt_tracker.h) ---
  int klt_window_px = 15;          ///< px, side of the square KLT window (odd)
  int klt_pyramid_levels = 4;      ///< pyramid levels above the full image (cv maxLevel)
  int klt_max_iterations = 30;     ///< per pyramid level
  double klt_epsilon = 0.01;       ///< px, iteration stops when the update is smaller
  double fb_threshold_px = 0.5;    ///< px, largest forward-backward round-trip error
  /// Start KLT at each feature's position predicted from the camera rotation
  /// between the frames (gyro), when the caller gives one (rotation_prediction.h).
  bool klt_predict_rotation = true;

  // --- outlier rejection (ransac_outlier_rejector.h) ---
  OutlierRejectionModel ransac_model = OutlierRejectionModel::kEssential;
  double ransac_threshold_px = 1.0;  ///< px, epipolar error, converted to normalized units by the focal length
  double ransac_confidence = 0.999;  ///< RANSAC success probability, in (0, 1)

  // --- image preprocessing (image_loader.h) ---
  EqualizationMode equalization = EqualizationMode::kNone;
  double clahe_clip_limit = 3.0;  ///< CLAHE contrast limit (cv::CLAHE clipLimit)
  int clahe_tile_size = 8;        ///< CLAHE grid: clahe_tile_size x clahe_tile_size tiles
  /// Optional mask image: non-zero pixels are usable, zero pixels (the robot's
  /// own body in view) get no features. Empty: the whole image is usable.
  std::string mask_path;
};

/// Empty when the options are usable; otherwise one sentence naming the first
/// bad field and its valid range.
std::string frontendOptionsProblem(const FrontendOptions& options);

/// Names of the enums in config files.
const EnumNames<EqualizationMode>& equalizationModeNames();
const EnumNames<OutlierRejectionModel>& outlierRejectionModelNames();

/// Reads the `frontend:` section (`in` is the section); absent keys keep their
/// values. Throws InputError (file, line, key) on a bad value.
void readFrontendOptions(ConfigReader& in, FrontendOptions& options);
/// Writes every key, so that readFrontendOptions of the result gives `options` back.
void writeFrontendOptions(ConfigWriter& out, const FrontendOptions& options);

}  // namespace skidvio
