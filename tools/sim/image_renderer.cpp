#include "tools/sim/image_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace skidvio::sim {

namespace {

constexpr double kFogGrey = 172.0;    ///< grey of the far fog and the horizon
constexpr double kZenithGrey = 235.0;
constexpr double kMinHitDistance = 1e-6;  ///< m
constexpr int kMaxAnisotropy = 4;  ///< texture samples per pixel along the footprint's major axis

double clamp01(double x) { return std::min(1.0, std::max(0.0, x)); }

double smoothstep(double a, double b, double x) {
  const double u = clamp01((x - a) / (b - a));
  return u * u * (3.0 - 2.0 * u);
}

/// Distance in the x-y plane from q to the segment a-b.
double segmentDistance(const Vec2& q, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? clamp01((q - a).dot(ab) / len2) : 0.0;
  return (q - (a + s * ab)).norm();
}

/// Ray-slab intersection of an axis-aligned box; entry distance and axis.
bool rayBox(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi, double& t_enter, int& axis) {
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (o[k] < lo[k] || o[k] > hi[k]) return false;
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    if (a > t0) {
      t0 = a;
      axis = k;
    }
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  if (axis < 0 || t0 < kMinHitDistance) return false;  // inside the box, or behind
  t_enter = t0;
  return true;
}

}  // namespace

ImageRenderer::ImageRenderer(const RenderOptions& options, const CameraModel& camera, const Terrain& terrain,
                             const LandmarkWorld& world, std::uint64_t seed,
                             const std::vector<Vec3>& camera_path_G)
    : options_(options),
      camera_(camera),
      terrain_(terrain),
      world_(world),
      seed_(seed),
      ground_texture_(mixHash(seed ^ 1)),
      wall_texture_(mixHash(seed ^ 2)),
      box_texture_(mixHash(seed ^ 3)),
      ground_tint_(mixHash(seed ^ 4), TextureOptions{40.0, 5.0, 2.0, 0.0, 1.0, 3.0, 1.5}) {
  if (!(options.landmark_radius_m > 0.0) || !(options.max_distance_m > 0.0) ||
      !(options.fog_start_m >= 0.0 && options.fog_start_m < options.max_distance_m) ||
      !(options.noise_sigma >= 0.0) || !(options.wall_clearance_m >= 0.0) || options.max_march_steps < 1 ||
      !(options.max_landmark_distance_m > 0.0) || !(options.height_grid_m >= 0.0))
    throw std::invalid_argument("render options: radius, distances and march steps must be positive, "
                                "fog_start_m below max_distance_m, noise_sigma, wall_clearance_m and height_grid_m >= 0");
  // |grad h| <= tan(steepest slope on the scaled area); a margin for the
  // ground outside that area.
  lipschitz_ = 1.5 * std::tan(terrain.maxSlopeOnGrid()) + 0.02;

  const auto& walls = world.walls();
  const auto& boxes = world.boxes();
  wall_drawn_.assign(walls.size(), true);
  box_drawn_.assign(boxes.size(), true);
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const Vec2 a = walls[i].centre - 0.5 * walls[i].length_m * walls[i].along;
    const Vec2 b = walls[i].centre + 0.5 * walls[i].length_m * walls[i].along;
    for (const Vec3& p : camera_path_G)
      if (segmentDistance(p.head<2>(), a, b) < options.wall_clearance_m) {
        wall_drawn_[i] = false;
        break;
      }
  }
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    for (const Vec3& p : camera_path_G) {
      const Vec2 q = (p.head<2>() - boxes[i].centre).cwiseAbs() - Vec2::Constant(boxes[i].half_m);
      if (q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) < options.wall_clearance_m) {
        box_drawn_[i] = false;
        break;
      }
    }
  }

  if (options.height_grid_m > 0.0) {
    Vec2 lo = Vec2::Constant(-100.0), hi = Vec2::Constant(100.0);
    if (!camera_path_G.empty()) {
      lo = hi = camera_path_G.front().head<2>();
      for (const Vec3& p : camera_path_G) {
        lo = lo.cwiseMin(p.head<2>());
        hi = hi.cwiseMax(p.head<2>());
      }
      lo -= Vec2::Constant(options.max_distance_m + 1.0);
      hi += Vec2::Constant(options.max_distance_m + 1.0);
    }
    grid_step_ = options.height_grid_m;
    grid_x0_ = lo.x();
    grid_y0_ = lo.y();
    grid_nx_ = static_cast<int>(std::ceil((hi.x() - lo.x()) / grid_step_)) + 1;
    grid_ny_ = static_cast<int>(std::ceil((hi.y() - lo.y()) / grid_step_)) + 1;
    grid_h_.resize(static_cast<std::size_t>(grid_nx_) * grid_ny_);
    for (int j = 0; j < grid_ny_; ++j)
      for (int i = 0; i < grid_nx_; ++i)
        grid_h_[static_cast<std::size_t>(j) * grid_nx_ + i] =
            static_cast<float>(terrain.height(grid_x0_ + i * grid_step_, grid_y0_ + j * grid_step_));
  }

  const int w = camera.width(), h = camera.height();
  rays_C_.assign(static_cast<std::size_t>(w) * h, Vec3::Zero());
  pixel_angle_.assign(rays_C_.size(), 1.0 / camera.intrinsics().fx);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::optional<Vec3> ray = camera.unprojectBearing(Vec2(u, v));
      if (ray && ray->allFinite()) rays_C_[static_cast<std::size_t>(v) * w + u] = *ray;
    }
  auto ray = [&](int u, int v) -> const Vec3& { return rays_C_[static_cast<std::size_t>(v) * w + u]; };
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Vec3& r = ray(u, v);
      if (r.isZero()) continue;
      double angle = 0.0;
      for (const auto& [du, dv] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= w || vv >= h || ray(uu, vv).isZero()) continue;
        angle = std::max(angle, (ray(uu, vv) - r).norm());
      }
      if (angle > 0.0) pixel_angle_[static_cast<std::size_t>(v) * w + u] = angle;
    }
}

double ImageRenderer::heightAt(double x, double y, double& h_x, double& h_y) const {
  const double gx = (x - grid_x0_) / grid_step_, gy = (y - grid_y0_) / grid_step_;
  if (grid_h_.empty() || !(gx >= 0.0 && gy >= 0.0 && gx < grid_nx_ - 1 && gy < grid_ny_ - 1)) {
    double h;
    terrain_.heightAndGradient(x, y, h, h_x, h_y);
    return h;
  }
  const int i = static_cast<int>(gx), j = static_cast<int>(gy);
  const double a = gx - i, b = gy - j;
  const float* row = &grid_h_[static_cast<std::size_t>(j) * grid_nx_ + i];
  const double h00 = row[0], h10 = row[1], h01 = row[grid_nx_], h11 = row[grid_nx_ + 1];
  h_x = ((h10 - h00) * (1.0 - b) + (h11 - h01) * b) / grid_step_;
  h_y = ((h01 - h00) * (1.0 - a) + (h11 - h10) * a) / grid_step_;
  return (h00 + (h10 - h00) * a) * (1.0 - b) + (h01 + (h11 - h01) * a) * b;
}

std::optional<double> ImageRenderer::groundDistance(const Vec3& o, const Vec3& d, double t_max) const {
  auto f_at = [&](double t, double* df_dt) {
    double h_x, h_y;
    const double h = heightAt(o.x() + t * d.x(), o.y() + t * d.y(), h_x, h_y);
    if (df_dt) *df_dt = d.z() - (h_x * d.x() + h_y * d.y());
    return o.z() + t * d.z() - h;
  };
  const double d_xy = std::hypot(d.x(), d.y());
  // f(t) = ray height above the ground falls at most this fast.
  const double max_fall = lipschitz_ * d_xy - d.z();
  if (max_fall <= 1e-12) return std::nullopt;  // rises faster than any slope
  double t = 0.0, df_dt = 0.0;
  double f = f_at(t, &df_dt);
  if (f <= 0.0) return std::nullopt;  // below the ground: nothing sensible to see
  double t_lo = t, f_lo = f, t_hi = -1.0, f_hi = 0.0;
  for (int i = 0; i < options_.max_march_steps; ++i) {
    const double safe = f / max_fall;  // cannot pass a root
    double step = safe;
    if (df_dt < 0.0) step = std::min(std::max(safe, -f / df_dt), 8.0 * safe);  // Newton, bounded
    double t_new = t + step;
    if (t_new > t_max) {
      if (t >= t_max) return std::nullopt;
      t_new = t_max;
    }
    const double f_new = f_at(t_new, &df_dt);
    if (f_new <= 0.0) {
      t_hi = t_new;
      f_hi = f_new;
      t_lo = t;
      f_lo = f;
      break;
    }
    if (f_new < 1e-7) return t_new;
    if (t_new >= t_max) return std::nullopt;
    t = t_new;
    f = f_new;
  }
  if (t_hi < 0.0) return std::nullopt;
  // Bracketed refinement (Illinois regula falsi): f(t_lo) > 0 >= f(t_hi).
  int side = 0;
  for (int i = 0; i < 60; ++i) {
    const double t_mid = (t_lo * f_hi - t_hi * f_lo) / (f_hi - f_lo);
    const double f_mid = f_at(t_mid, nullptr);
    if (std::abs(f_mid) < 1e-8 || t_hi - t_lo < 1e-9) return t_mid;
    if (f_mid > 0.0) {
      t_lo = t_mid;
      f_lo = f_mid;
      if (side == 1) f_hi *= 0.5;
      side = 1;
    } else {
      t_hi = t_mid;
      f_hi = f_mid;
      if (side == -1) f_lo *= 0.5;
      side = -1;
    }
  }
  return 0.5 * (t_lo + t_hi);
}

std::optional<SurfaceHit> ImageRenderer::hitAmong(const Vec3& o, const Vec3& d, const std::vector<int>& walls,
                                                  const std::vector<int>& boxes) const {
  SurfaceHit best;
  best.distance_m = options_.max_distance_m;
  bool found = false;
  for (int i : walls) {
    const Wall& wall = world_.walls()[static_cast<std::size_t>(i)];
    const Vec3 n(-wall.along.y(), wall.along.x(), 0.0);
    const double denom = n.dot(d);
    if (std::abs(denom) < 1e-12) continue;
    const double t = (n.x() * (wall.centre.x() - o.x()) + n.y() * (wall.centre.y() - o.y())) / denom;
    if (t < kMinHitDistance || t >= best.distance_m) continue;
    const Vec3 q = o + t * d;
    const double s = wall.along.dot(q.head<2>() - wall.centre);
    if (std::abs(s) > 0.5 * wall.length_m || q.z() < wall.base_z - kBuriedDepthM ||
        q.z() > wall.base_z + wall.height_m)
      continue;
    best = {SurfaceHit::Kind::kWall, t, q, denom > 0.0 ? Vec3(-n) : n, i};
    found = true;
  }
  for (int i : boxes) {
    const Box& box = world_.boxes()[static_cast<std::size_t>(i)];
    const Vec3 lo(box.centre.x() - box.half_m, box.centre.y() - box.half_m, box.base_z - kBuriedDepthM);
    const Vec3 hi(box.centre.x() + box.half_m, box.centre.y() + box.half_m, box.base_z + box.height_m);
    double t = 0.0;
    int axis = 0;
    if (!rayBox(o, d, lo, hi, t, axis) || t >= best.distance_m) continue;
    Vec3 n = Vec3::Zero();
    n[axis] = d[axis] > 0.0 ? -1.0 : 1.0;
    best = {SurfaceHit::Kind::kBox, t, o + t * d, n, i};
    found = true;
  }
  if (const std::optional<double> t = groundDistance(o, d, best.distance_m)) {
    if (*t < best.distance_m || !found) {
      const Vec3 q = o + *t * d;
      double h_x, h_y;
      heightAt(q.x(), q.y(), h_x, h_y);
      best = {SurfaceHit::Kind::kGround, *t, q, Vec3(-h_x, -h_y, 1.0).normalized(), -1};
      found = true;
    }
  }
  if (!found) return std::nullopt;
  return best;
}

std::optional<SurfaceHit> ImageRenderer::firstHit(const Vec3& origin_G, const Vec3& dir_G) const {
  std::vector<int> walls, boxes;
  for (std::size_t i = 0; i < wall_drawn_.size(); ++i)
    if (wall_drawn_[i]) walls.push_back(static_cast<int>(i));
  for (std::size_t i = 0; i < box_drawn_.size(); ++i)
    if (box_drawn_[i]) boxes.push_back(static_cast<int>(i));
  return hitAmong(origin_G, dir_G.normalized(), walls, boxes);
}

std::optional<SurfaceHit> ImageRenderer::surfaceAtPixel(const Pose& T_G_C, const Vec2& uv) const {
  const std::optional<Vec3> ray = camera_.unprojectBearing(uv);
  if (!ray) return std::nullopt;
  return firstHit(T_G_C.p, T_G_C.R * *ray);
}

double ImageRenderer::shade(const SurfaceHit& hit, double fp) const {
  const Vec3& q = hit.p_G;
  switch (hit.kind) {
    case SurfaceHit::Kind::kGround: {
      const double tint = ground_tint_.value(q.x(), q.y(), fp);
      return 118.0 + 22.0 * tint + 88.0 * ground_texture_.value(q.x(), q.y(), fp);
    }
    case SurfaceHit::Kind::kWall: {
      const Wall& wall = world_.walls()[static_cast<std::size_t>(hit.index)];
      const double s = wall.along.dot(q.head<2>() - wall.centre) + 500.0 * hit.index;
      return 140.0 + 80.0 * wall_texture_.value(s, q.z(), fp);
    }
    case SurfaceHit::Kind::kBox: {
      const double off = 300.0 * hit.index;
      const double a = std::abs(hit.normal_G.x()) > 0.5 ? q.y() : q.x();
      const double b = std::abs(hit.normal_G.z()) > 0.5 ? q.y() : q.z();
      return 105.0 + 85.0 * box_texture_.value(a + off, b, fp);
    }
  }
  return 0.0;
}

double ImageRenderer::skyGrey(const Vec3& d) const {
  return kFogGrey + (kZenithGrey - kFogGrey) * smoothstep(0.0, 0.6, d.z());
}

cv::Mat ImageRenderer::render(const Pose& T_G_C, std::uint64_t frame_index) const {
  const int w = camera_.width(), h = camera_.height();
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<double> grey(n, 0.0);
  std::vector<double> depth(n, std::numeric_limits<double>::infinity());
  const Vec3& o = T_G_C.p;
  const Mat3& R = T_G_C.R;

  // Walls and boxes that can be within range.
  std::vector<int> walls, boxes;
  const double range = options_.max_distance_m;
  for (std::size_t i = 0; i < world_.walls().size(); ++i) {
    const Wall& wall = world_.walls()[i];
    if (wall_drawn_[i] && (wall.centre - o.head<2>()).norm() < range + 0.5 * wall.length_m)
      walls.push_back(static_cast<int>(i));
  }
  for (std::size_t i = 0; i < world_.boxes().size(); ++i) {
    const Box& box = world_.boxes()[i];
    if (box_drawn_[i] && (box.centre - o.head<2>()).norm() < range + 2.0 * box.half_m)
      boxes.push_back(static_cast<int>(i));
  }

  for (std::size_t k = 0; k < n; ++k) {
    if (rays_C_[k].isZero()) continue;
    const Vec3 d = R * rays_C_[k];
    const std::optional<SurfaceHit> hit = hitAmong(o, d, walls, boxes);
    if (!hit) {
      grey[k] = skyGrey(d);
      continue;
    }
    // The pixel's footprint on the surface is an ellipse: minor axis
    // t * angle, major axis t * angle / cos(incidence) along the ray's
    // direction in the surface. Anisotropic filtering: up to
    // kMaxAnisotropy texture samples along the major axis, each low-passed
    // for the minor axis.
    const double cos_incidence = std::max(std::abs(hit->normal_G.dot(d)), 0.02);
    const double minor = hit->distance_m * pixel_angle_[k];
    const double major = minor / cos_incidence;
    const int samples = std::min(kMaxAnisotropy, static_cast<int>(std::ceil(major / minor - 0.25)));
    double value = 0.0;
    if (samples <= 1) {
      value = shade(*hit, minor);
    } else {
      const Vec3 along = (d - d.dot(hit->normal_G) * hit->normal_G).normalized();
      const double spacing = major / samples;
      SurfaceHit sample = *hit;
      for (int i = 0; i < samples; ++i) {
        sample.p_G = hit->p_G + ((i + 0.5) - 0.5 * samples) * spacing * along;
        value += shade(sample, std::max(minor, major / kMaxAnisotropy));
      }
      value /= samples;
    }
    const double fog = smoothstep(options_.fog_start_m, options_.max_distance_m, hit->distance_m);
    grey[k] = (1.0 - fog) * value + fog * kFogGrey;
    depth[k] = hit->distance_m;
  }

  // Landmark discs, far to near.
  const Pose T_C_G = T_G_C.inverse();
  const double radius = options_.landmark_radius_m;
  const double fx = camera_.intrinsics().fx;
  struct Item {
    double z;
    int index;
    Vec2 uv;
  };
  std::vector<Item> items;
  for (int i : world_.near(o, options_.max_landmark_distance_m)) {
    const Vec3 p_C = T_C_G * world_.landmarks()[static_cast<std::size_t>(i)];
    if (p_C.z() < 0.3) continue;
    const std::optional<Vec2> uv = camera_.project(p_C);
    if (!uv) continue;
    const double r_px = 1.3 * fx * radius / p_C.z() + 2.0;
    if (uv->x() < -r_px || uv->y() < -r_px || uv->x() > w - 1 + r_px || uv->y() > h - 1 + r_px) continue;
    items.push_back({p_C.z(), i, *uv});
  }
  std::sort(items.begin(), items.end(),
            [](const Item& a, const Item& b) { return a.z != b.z ? a.z > b.z : a.index < b.index; });
  for (const Item& item : items) {
    const Vec3& P = world_.landmarks()[static_cast<std::size_t>(item.index)];
    Vec3 normal = world_.surfaceNormals()[static_cast<std::size_t>(item.index)];
    if (normal.isZero()) normal = (o - P).normalized();  // in the air: facing the camera
    const double polarity = (mixHash(seed_ ^ mixHash(static_cast<std::uint64_t>(item.index))) & 1) ? 1.0 : -1.0;
    const double r_px = 1.3 * fx * radius / item.z + 2.0;
    const int u0 = std::max(0, static_cast<int>(std::floor(item.uv.x() - r_px)));
    const int u1 = std::min(w - 1, static_cast<int>(std::ceil(item.uv.x() + r_px)));
    const int v0 = std::max(0, static_cast<int>(std::floor(item.uv.y() - r_px)));
    const int v1 = std::min(h - 1, static_cast<int>(std::ceil(item.uv.y() + r_px)));
    const double plane = normal.dot(P - o);
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        const std::size_t k = static_cast<std::size_t>(v) * w + u;
        if (rays_C_[k].isZero()) continue;
        const Vec3 d = R * rays_C_[k];
        const double denom = normal.dot(d);
        if (std::abs(denom) < 1e-3) continue;
        const double t = plane / denom;
        if (t <= 0.0 || t > depth[k] * (1.0 + 1e-3) + 0.01) continue;  // behind, or occluded
        const double r = (o + t * d - P).norm();
        const double fp = t * pixel_angle_[k] / std::sqrt(std::abs(denom));
        if (r > radius + fp) continue;
        const double coverage = clamp01((radius - r) / fp + 0.5);
        const double inner = clamp01((0.45 * radius - r) / fp + 0.5);
        const double value = 128.0 + polarity * 95.0 * (inner - 0.7 * (1.0 - inner));
        const double fog = smoothstep(options_.fog_start_m, options_.max_distance_m, t);
        grey[k] += coverage * ((1.0 - fog) * value + fog * kFogGrey - grey[k]);
        if (coverage > 0.5) depth[k] = std::min(depth[k], t);
      }
  }

  cv::Mat image(h, w, CV_8UC1);
  std::mt19937_64 rng(mixHash(seed_ ^ mixHash(frame_index + 0x6e6f697365ULL)));
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int v = 0; v < h; ++v) {
    unsigned char* row = image.ptr<unsigned char>(v);
    for (int u = 0; u < w; ++u) {
      const std::size_t k = static_cast<std::size_t>(v) * w + u;
      double g = grey[k];
      if (rays_C_[k].isZero()) {
        row[u] = 0;
        continue;
      }
      if (options_.noise_sigma > 0.0) g += options_.noise_sigma * noise(rng);
      row[u] = static_cast<unsigned char>(std::lround(std::min(255.0, std::max(0.0, g))));
    }
  }
  return image;
}

}  // namespace skidvio::sim
