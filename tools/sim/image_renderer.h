#pragma once
/// Renders the simulated world as the simulated camera sees it: 8-bit grey
/// images for `skidvio simulate --render` (docs/simulator.md, "Rendered
/// images"), so the visual frontend runs on images whose geometry is the
/// simulator's ground truth.
///
/// What is drawn, per pixel of the camera (ray through the pixel centre from
/// CameraModel::unprojectBearing, computed once; pixels that do not unproject
/// stay black):
/// - the ground: the first intersection of the ray with the height field
///   Terrain::height (sampled on a fine grid, RenderOptions::height_grid_m;
///   Lipschitz-safe marching with Newton steps, then a bracketed
///   refinement), shaded with a procedural texture of (x, y) in G;
/// - walls and boxes of the LandmarkWorld as solid textured quads (texture of
///   their own surface coordinates), except those the camera path passes
///   closer than wall_clearance_m (the robot would drive through them: the
///   tracks simulator has no occlusion, so the world does not avoid them);
/// - every landmark within range as a disc of landmark_radius_m, painted on
///   its surface (ground, wall or box face) or, in the air, facing the camera,
///   with a centred dot-and-ring pattern, occluded by nearer surfaces;
/// - sky above the horizon (a smooth gradient) and distance fog towards
///   max_distance_m, so the end of the rendered range makes no edge;
/// - optional Gaussian pixel noise seeded by (seed, frame index).
/// Not modelled: lighting and shadows, motion blur, rolling shutter, lens
/// vignetting, exposure changes.
///
/// Everything is a pure function of (seed, frame index, T_G_C): the same
/// inputs give the same bytes on any number of threads. render() is const
/// and thread-safe.
#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <vector>

#include "core/camera_model.h"
#include "core/pose.h"
#include "tools/sim/landmark_world.h"
#include "tools/sim/procedural_texture.h"
#include "tools/sim/terrain.h"

namespace skidvio::sim {

struct RenderOptions {
  double landmark_radius_m = 0.08;  ///< radius of the landmark discs, m
  double max_landmark_distance_m = 50.0;  ///< landmarks farther from the camera are not drawn, m
  double max_distance_m = 80.0;     ///< rays end here, m
  double fog_start_m = 30.0;        ///< fog grows from here to max_distance_m, m
  double noise_sigma = 1.0;         ///< Gaussian pixel noise, grey levels; 0 = none
  double wall_clearance_m = 0.6;    ///< walls and boxes nearer than this to the camera path are not drawn, m
  int max_march_steps = 160;        ///< per ray
  /// Spacing of the height grid that stands for the terrain: the ground drawn
  /// is its bilinear interpolation (within ~0.2 mm of Terrain::height for the
  /// simulator's smooth terrains, 4x cheaper to march), m; 0 = the exact field.
  double height_grid_m = 0.25;
};

/// The surface seen along a ray: its point in G and what it is.
struct SurfaceHit {
  enum class Kind { kGround, kWall, kBox };
  Kind kind = Kind::kGround;
  double distance_m = 0.0;  ///< along the unit ray, m
  Vec3 p_G = Vec3::Zero();
  Vec3 normal_G = Vec3::UnitZ();
  int index = -1;           ///< wall or box index
};

class ImageRenderer {
 public:
  /// camera_path_G: the camera positions of the run (for wall_clearance_m;
  /// empty: every wall and box is drawn; and the area of the height grid:
  /// the path's bounding box grown by max_distance_m, or 100 m around the
  /// origin when empty). The camera, terrain and world must
  /// outlive the renderer. Throws std::invalid_argument on bad options.
  ImageRenderer(const RenderOptions& options, const CameraModel& camera, const Terrain& terrain,
                const LandmarkWorld& world, std::uint64_t seed, const std::vector<Vec3>& camera_path_G = {});

  /// The CV_8UC1 image (camera width x height) seen from T_G_C; frame_index
  /// seeds the pixel noise.
  cv::Mat render(const Pose& T_G_C, std::uint64_t frame_index) const;

  /// The first surface (ground, wall or box; not landmark discs) along the
  /// unit ray dir_G from origin_G, within max_distance_m.
  std::optional<SurfaceHit> firstHit(const Vec3& origin_G, const Vec3& dir_G) const;

  /// The surface seen at pixel uv from T_G_C (firstHit of its ray).
  std::optional<SurfaceHit> surfaceAtPixel(const Pose& T_G_C, const Vec2& uv) const;

  /// Which walls and boxes are drawn (wall_clearance_m).
  const std::vector<bool>& wallDrawn() const { return wall_drawn_; }
  const std::vector<bool>& boxDrawn() const { return box_drawn_; }

 private:
  std::optional<double> groundDistance(const Vec3& o, const Vec3& d, double t_max) const;
  /// firstHit over the given walls and boxes (indices) and the ground.
  std::optional<SurfaceHit> hitAmong(const Vec3& o, const Vec3& d, const std::vector<int>& walls,
                                     const std::vector<int>& boxes) const;
  /// Grey level (0..255, before fog) of a surface hit seen with footprint fp (m).
  double shade(const SurfaceHit& hit, double footprint_m) const;
  double skyGrey(const Vec3& dir_G) const;

  /// Height on the cached grid, or the exact terrain outside it.
  double heightAt(double x, double y, double& h_x, double& h_y) const;

  RenderOptions options_;
  const CameraModel& camera_;
  const Terrain& terrain_;
  const LandmarkWorld& world_;
  std::uint64_t seed_;
  double lipschitz_;  ///< bound on |grad h| for the march
  ProceduralTexture ground_texture_, wall_texture_, box_texture_, ground_tint_;
  std::vector<bool> wall_drawn_, box_drawn_;
  // Height grid: h at (grid_x0_ + i * step, grid_y0_ + j * step), row j.
  double grid_x0_ = 0.0, grid_y0_ = 0.0, grid_step_ = 0.0;
  int grid_nx_ = 0, grid_ny_ = 0;
  std::vector<float> grid_h_;
  // Per pixel (row-major): unit ray in C (zero when the pixel does not
  // unproject) and the angle one pixel spans, rad.
  std::vector<Vec3> rays_C_;
  std::vector<double> pixel_angle_;
};

}  // namespace skidvio::sim
