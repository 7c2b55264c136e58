// The simulator's image renderer (tools/sim/image_renderer.h) and image export
// (tools/sim/image_export.h): determinism, landmark discs and the textured
// ground where the camera model puts them, and the frontend tracking rendered
// frames with the motion's geometry.
#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>
#include <sstream>
#include <vector>

#include "core/camera_model.h"
#include "core/so3.h"
#include "frontend/feature_tracker.h"
#include "support/temp_dir.h"
#include "tools/sim/image_export.h"
#include "tools/sim/image_renderer.h"

using namespace skidvio;
using namespace skidvio::sim;

namespace {

/// The sim robot's camera (config/sim_robot.yaml), optionally scaled down.
std::shared_ptr<const CameraModel> simCamera(double scale = 1.0) {
  CameraIntrinsics k;
  k.distortion = DistortionModel::kRadtan;
  k.fx = k.fy = 380.0 * scale;
  k.cx = 320.0 * scale - 0.5;
  k.cy = 200.0 * scale - 0.5;
  k.distortion_coeffs = {-0.12, 0.02, 1.0e-4, -5.0e-5};
  k.width = static_cast<int>(640 * scale);
  k.height = static_cast<int>(400 * scale);
  return std::shared_ptr<const CameraModel>(makeCamera(k));
}

/// Rolling ground (6 deg) with a world of landmarks, walls and boxes around
/// a straight 40 m path along +x.
struct Scene {
  Scene() : terrain(terrainOptions(), terrain_rng), world(WorldOptions{}, terrain, path(), world_rng) {}
  static TerrainOptions terrainOptions() {
    TerrainOptions o;
    o.max_slope_deg = 6.0;
    return o;
  }
  std::vector<Vec3> path() const {
    std::vector<Vec3> p;
    for (double x = 0.0; x <= 40.0; x += 0.5) p.emplace_back(x, 0.0, terrain.height(x, 0.0) + 0.3);
    return p;
  }
  std::mt19937_64 terrain_rng{11}, world_rng{12};
  Terrain terrain;
  LandmarkWorld world;
};

/// Camera 0.3 m above the ground at (x, y), looking along yaw (rad from +x)
/// and pitched down by pitch (rad).
Pose cameraPose(const Terrain& terrain, double x, double y, double yaw, double pitch = 0.0) {
  Mat3 R_G_C0;  // columns: C's x (right), y (down), z (forward) in G for yaw 0
  R_G_C0 << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Pose T;
  T.R = Exp(Vec3(0, 0, yaw)) * R_G_C0 * Exp(Vec3(-pitch, 0, 0));
  T.p = Vec3(x, y, terrain.height(x, y) + 0.3);
  return T;
}

std::string fileBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

TEST_CASE("Rendering is deterministic per seed and frame, on any number of threads", "[render]") {
  const Scene scene;
  const auto camera = simCamera(0.25);
  const ImageRenderer renderer(RenderOptions{}, *camera, scene.terrain, scene.world, 5);
  const Pose T = cameraPose(scene.terrain, 0.0, 0.0, 0.0);
  const cv::Mat a = renderer.render(T, 3), b = renderer.render(T, 3);
  REQUIRE(a.type() == CV_8UC1);
  REQUIRE(a.cols == camera->width());
  REQUIRE(a.rows == camera->height());
  CHECK(cv::norm(a, b, cv::NORM_INF) == 0.0);
  // Another frame index: other pixel noise, same scene.
  const cv::Mat c = renderer.render(T, 4);
  CHECK(cv::norm(a, c, cv::NORM_INF) > 0.0);
  CHECK(cv::norm(a, c, cv::NORM_L1) / a.total() < 2.0);
  // Another seed: another texture.
  const ImageRenderer other(RenderOptions{}, *camera, scene.terrain, scene.world, 6);
  CHECK(cv::norm(a, other.render(T, 3), cv::NORM_L1) / a.total() > 10.0);
  // The image has texture: a spread of grey levels.
  cv::Scalar mean, stddev;
  cv::meanStdDev(a, mean, stddev);
  CHECK(stddev[0] > 20.0);

  // writeRenderedImages: the same files with 1 and 2 threads, every 2nd frame.
  std::vector<TimeNs> t_ns;
  std::vector<Pose> poses;
  for (int i = 0; i < 5; ++i) {
    t_ns.push_back(1000000000LL + i * 100000000LL);
    poses.push_back(cameraPose(scene.terrain, 0.3 * i, 0.0, 0.02 * i));
  }
  test::TempDir one, two;
  ImageExportOptions opt;
  opt.every = 2;
  opt.threads = 1;
  const ImageExportStats s1 = writeRenderedImages(renderer, t_ns, poses, one.path(), opt);
  opt.threads = 2;
  const ImageExportStats s2 = writeRenderedImages(renderer, t_ns, poses, two.path(), opt);
  CHECK(s1.images == 3);
  CHECK(s2.images == 3);
  CHECK(s1.bytes == s2.bytes);
  const std::string list = fileBytes(one.path() / "cam0" / "data.csv");
  CHECK(list == fileBytes(two.path() / "cam0" / "data.csv"));
  CHECK(list.rfind("#timestamp [ns],filename", 0) == 0);
  CHECK(list.find("1200000000,1200000000.png") != std::string::npos);
  CHECK(list.find("1100000000") == std::string::npos);
  for (const TimeNs t : {t_ns[0], t_ns[2], t_ns[4]}) {
    const auto name = std::filesystem::path("cam0") / "data" / (std::to_string(t) + ".png");
    REQUIRE(std::filesystem::exists(one.path() / name));
    CHECK(fileBytes(one.path() / name) == fileBytes(two.path() / name));
  }
  // The PNG decodes to the rendered image of its frame.
  const std::string png = fileBytes(one.path() / "cam0" / "data" / (std::to_string(t_ns[2]) + ".png"));
  const cv::Mat decoded = cv::imdecode(std::vector<unsigned char>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
  CHECK(cv::norm(decoded, renderer.render(poses[2], 2), cv::NORM_INF) == 0.0);
}

TEST_CASE("A landmark's disc is drawn around its projected pixel", "[render]") {
  const Scene scene;
  const auto camera = simCamera(0.5);
  RenderOptions big, none;
  big.noise_sigma = none.noise_sigma = 0.0;
  big.landmark_radius_m = 0.15;
  none.landmark_radius_m = 1e-6;  // as good as no discs
  const ImageRenderer with(big, *camera, scene.terrain, scene.world, 5);
  const ImageRenderer without(none, *camera, scene.terrain, scene.world, 5);
  int checked = 0;
  for (const double x : {0.0, 8.0, 16.0}) {
    const Pose T_G_C = cameraPose(scene.terrain, x, 0.0, 0.0);
    const Pose T_C_G = T_G_C.inverse();
    cv::Mat diff;
    cv::absdiff(with.render(T_G_C, 0), without.render(T_G_C, 0), diff);
    // Landmarks 2-6 m ahead whose discs are alone in their neighbourhood and
    // not hidden: the centroid of the changed pixels is the projection.
    std::vector<Vec2> uvs;
    std::vector<double> depths;
    for (const Vec3& p_G : scene.world.landmarks()) {
      const Vec3 p_C = T_C_G * p_G;
      const auto uv = p_C.z() > 0.5 ? camera->project(p_C) : std::nullopt;
      uvs.push_back(uv && camera->inImage(*uv, 20.0) ? *uv : Vec2(-1e9, -1e9));
      depths.push_back(p_C.z());
    }
    for (std::size_t i = 0; i < uvs.size(); ++i) {
      if (uvs[i].x() < -1e8 || depths[i] < 1.5 || depths[i] > 8.0) continue;
      const double r_px = 190.0 * 0.15 / depths[i];
      bool alone = true;
      for (std::size_t j = 0; j < uvs.size(); ++j)
        if (j != i && depths[j] > 0.3 && (uvs[j] - uvs[i]).norm() < 1.5 * (r_px + 190.0 * 0.15 / depths[j]) + 4.0)
          alone = false;
      if (!alone) continue;
      // Not even partly hidden: the centre and 8 points on the rim are in front
      // of every surface.
      const Vec3& P = scene.world.landmarks()[i];
      Vec3 n = scene.world.surfaceNormals()[i];
      if (n.isZero()) n = (T_G_C.p - P).normalized();
      const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
      bool visible = true;
      for (int k = 0; k <= 8; ++k) {
        const Vec3 X = k == 8 ? P : Vec3(P + 0.15 * (std::cos(k * M_PI / 4) * e1 + std::sin(k * M_PI / 4) * e2));
        const auto uv = camera->project(T_C_G * X);
        const auto hit = uv ? with.surfaceAtPixel(T_G_C, *uv) : std::nullopt;
        if (!uv || (hit && hit->distance_m < (X - T_G_C.p).norm() - 0.05)) visible = false;
      }
      if (!visible) continue;
      double sum = 0.0, su = 0.0, sv = 0.0;
      const int r = static_cast<int>(std::ceil(1.5 * r_px)) + 2;
      const int u0 = static_cast<int>(std::lround(uvs[i].x())), v0 = static_cast<int>(std::lround(uvs[i].y()));
      for (int v = v0 - r; v <= v0 + r; ++v)
        for (int u = u0 - r; u <= u0 + r; ++u) {
          if (diff.at<unsigned char>(v, u) == 0) continue;
          sum += 1.0;
          su += u;
          sv += v;
        }
      INFO("landmark " << i << " at " << uvs[i].transpose() << ", depth " << depths[i]);
      REQUIRE(sum > 0.5 * M_PI * r_px * r_px);  // the disc is there
      CHECK(sum < 2.0 * M_PI * (r_px + 1.5) * (r_px + 1.5));  // and not much more
      CHECK((Vec2(su / sum, sv / sum) - uvs[i]).norm() < 0.5);
      ++checked;
    }
  }
  CHECK(checked >= 4);
}

TEST_CASE("The rendered ground moves with G as the camera model projects it", "[render]") {
  const Scene scene;
  const auto camera = simCamera(0.5);
  RenderOptions o;
  o.noise_sigma = 0.0;
  const ImageRenderer renderer(o, *camera, scene.terrain, scene.world, 9);
  // 10 m along the path: sloping ground; the second view 3 cm to the left,
  // 2 cm ahead and turned 1.5 deg left. (A larger step forward stretches the
  // near ground by 10-25 % between the views, which KLT's translational model
  // follows only to ~1 px: that is the frontend's limit, not the renderer's.)
  const Pose A = cameraPose(scene.terrain, 10.0, 0.0, 0.0, 0.05);
  const Pose B = cameraPose(scene.terrain, 10.02, 0.03, 0.026, 0.05);
  const cv::Mat image_a = renderer.render(A, 0), image_b = renderer.render(B, 1);

  std::vector<cv::Point2f> from, predicted;
  for (int v = 10; v < camera->height() - 10; v += 3)
    for (int u = 10; u < camera->width() - 10; u += 6) {
      const auto hit = renderer.surfaceAtPixel(A, Vec2(u, v));
      if (!hit || hit->distance_m < 2.0 || hit->distance_m > 15.0) continue;
      if (hit->kind == SurfaceHit::Kind::kGround) {
        // The ray meets the height field (its 0.25 m grid), and the point projects back.
        REQUIRE(std::abs(hit->p_G.z() - scene.terrain.height(hit->p_G.x(), hit->p_G.y())) < 1e-3);
        const auto back = camera->project(A.inverse() * hit->p_G);
        REQUIRE(back);
        REQUIRE((*back - Vec2(u, v)).norm() < 1e-6);
      }
      const auto uv_b = camera->project(B.inverse() * hit->p_G);
      if (!uv_b || !camera->inImage(*uv_b, 12.0)) continue;
      // Skip pixels near a landmark disc or a silhouette: the test is about surfaces.
      bool clean = true;
      for (const Vec2& d : {Vec2(6, 0), Vec2(-6, 0), Vec2(0, 6), Vec2(0, -6)}) {
        const auto near = renderer.surfaceAtPixel(A, Vec2(u, v) + d);
        if (!near || near->kind != hit->kind || near->index != hit->index) clean = false;
      }
      for (const Vec3& p : scene.world.landmarks()) {
        const Vec3 p_C = A.inverse() * p;
        const auto uv = p_C.z() > 0.3 ? camera->project(p_C) : std::nullopt;
        if (uv && (*uv - Vec2(u, v)).norm() < 190.0 * 0.08 / p_C.z() + 10.0) clean = false;
      }
      if (!clean) continue;
      from.emplace_back(static_cast<float>(u), static_cast<float>(v));
      predicted.emplace_back(static_cast<float>(uv_b->x()), static_cast<float>(uv_b->y()));
    }
  REQUIRE(from.size() > 100);
  std::vector<cv::Point2f> tracked = predicted;
  std::vector<unsigned char> status;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(image_a, image_b, from, tracked, status, err, cv::Size(15, 15), 2,
                           cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 0.001),
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<double> errors;
  for (std::size_t i = 0; i < from.size(); ++i)
    if (status[i]) errors.push_back(std::hypot(tracked[i].x - predicted[i].x, tracked[i].y - predicted[i].y));
  INFO(errors.size() << " of " << from.size() << " tracked; median " << percentile(errors, 0.5) << " px, 90% "
                     << percentile(errors, 0.9) << " px");
  CHECK(errors.size() > 0.9 * from.size());
  // Measured: median 0.13 px, 90 % 0.30 px (a pure shift of the texture: 0.016 px).
  CHECK(percentile(errors, 0.5) < 0.2);
  CHECK(percentile(errors, 0.9) < 0.5);
}

TEST_CASE("The frontend tracks rendered frames with the motion's geometry", "[render]") {
  const Scene scene;
  const auto camera = simCamera(1.0);
  const ImageRenderer renderer(RenderOptions{}, *camera, scene.terrain, scene.world, 21);
  // A keyframe step: 0.2 m ahead and 2 deg left, on sloping ground.
  const Pose A = cameraPose(scene.terrain, 14.0, 0.0, 0.0);
  const Pose B = cameraPose(scene.terrain, 14.2, 0.005, 2.0 * M_PI / 180.0);
  FrontendOptions options;
  FeatureTracker tracker(options, camera);
  const FeatureFrame fa = tracker.track(1000, renderer.render(A, 0));
  TrackingStats stats;
  const FeatureFrame fb = tracker.track(2000, renderer.render(B, 1), &stats);
  INFO("tracked " << stats.tracked << ", lost flow " << stats.lost_flow << ", fb " << stats.lost_fb << ", ransac "
                  << stats.lost_ransac << ", border " << stats.lost_border);
  CHECK(fa.features.size() >= static_cast<std::size_t>(0.9 * options.num_features));
  // Measured: 70 of 150 continue; most losses are the near ground (0.6-2 m
  // ahead), which a 0.2 m step stretches by 10-40 %, beyond KLT's translation.
  CHECK(stats.tracked >= static_cast<int>(0.4 * options.num_features));
  // Tracked features move as the surface under them does.
  std::vector<double> errors;
  for (const FeatureObservation& b : fb.features) {
    const auto a = std::find_if(fa.features.begin(), fa.features.end(),
                                [&](const FeatureObservation& f) { return f.feature_id == b.feature_id; });
    if (a == fa.features.end()) continue;
    // The point seen: a landmark disc's centre when the feature is on one,
    // else the surface at the pixel.
    std::optional<Vec3> p_G;
    for (const Vec3& p : scene.world.landmarks()) {
      const Vec3 p_C = A.inverse() * p;
      const auto uv = p_C.z() > 0.3 ? camera->project(p_C) : std::nullopt;
      if (uv && (*uv - a->uv).norm() < 380.0 * RenderOptions{}.landmark_radius_m / p_C.z() + 1.0) p_G = p;
    }
    if (!p_G) {
      const auto hit = renderer.surfaceAtPixel(A, a->uv);
      if (hit) p_G = hit->p_G;
    }
    if (!p_G) continue;
    const auto uv = camera->project(B.inverse() * *p_G);
    if (uv) errors.push_back((*uv - b.uv).norm());
  }
  REQUIRE(errors.size() >= 50);
  // Measured: median 0.74 px, 80 % 1.7 px (tracks.csv has 1 px per axis: median 1.18 px).
  INFO(errors.size() << " tracks: median " << percentile(errors, 0.5) << " px, 80% " << percentile(errors, 0.8)
                     << " px");
  CHECK(percentile(errors, 0.5) < 1.0);
  CHECK(percentile(errors, 0.8) < 2.5);
}
