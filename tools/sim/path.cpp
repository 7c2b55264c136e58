#include "tools/sim/path.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace skidvio::sim {

Vec2 Path::at(double arc) const {
  if (points.empty()) return Vec2::Zero();
  if (arc <= 0.0) return points.front();
  if (arc >= s.back()) return points.back();
  const auto it = std::upper_bound(s.begin(), s.end(), arc);
  const std::size_t i = static_cast<std::size_t>(it - s.begin());
  const double f = (arc - s[i - 1]) / std::max(s[i] - s[i - 1], 1e-12);
  return points[i - 1] + f * (points[i] - points[i - 1]);
}

Path makePath(const std::vector<Vec2>& pts, double spacing_m, bool closed) {
  std::vector<double> cum(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) cum[i] = cum[i - 1] + (pts[i] - pts[i - 1]).norm();
  Path raw;
  raw.points = pts;
  raw.s = cum;
  Path out;
  out.closed = closed;
  const double L = cum.empty() ? 0.0 : cum.back();
  const int n = std::max(1, static_cast<int>(std::ceil(L / spacing_m)));
  for (int i = 0; i <= n; ++i) {
    const double arc = L * i / n;
    out.points.push_back(raw.at(arc));
    out.s.push_back(arc);
  }
  return out;
}

Path makeLoopPath(double length_m, double wiggle_m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double aspect = 1.2 + 0.6 * unit(rng);
  double amp[2], phase[2];
  for (int k = 0; k < 2; ++k) {
    amp[k] = 0.08 * unit(rng);
    phase[k] = 2.0 * M_PI * unit(rng);
  }
  double wamp[3], wphase[3];
  int wk[3];
  for (int k = 0; k < 3; ++k) {
    wk[k] = 5 + 2 * k;
    wamp[k] = wiggle_m * (0.4 + 0.6 * unit(rng)) / 3.0;
    wphase[k] = 2.0 * M_PI * unit(rng);
  }
  const int M = 4000;
  auto curve = [&](double scale) {
    std::vector<Vec2> base(M + 1), pts(M + 1);
    for (int i = 0; i <= M; ++i) {
      const double th = -M_PI / 2.0 + 2.0 * M_PI * i / M;
      const double r = 1.0 + amp[0] * std::cos(2 * th + phase[0]) + amp[1] * std::cos(3 * th + phase[1]);
      base[i] = scale * Vec2(aspect * r * std::cos(th), r * std::sin(th));
    }
    for (int i = 0; i <= M; ++i) {
      const Vec2 tangent = (base[(i + 1) % M] - base[(i + M - 1) % M]).normalized();
      const Vec2 normal(-tangent.y(), tangent.x());
      const double th = 2.0 * M_PI * i / M;
      double w = 0.0;  // sin(k th) vanishes at the start: the loop starts on the ellipse
      for (int k = 0; k < 3; ++k) w += wamp[k] * std::sin(wk[k] * th + wphase[k]) * std::sin(0.5 * th) * std::sin(0.5 * th);
      pts[i] = base[i] + w * normal;
    }
    pts[M] = pts[0];
    return pts;
  };
  auto lengthOf = [](const std::vector<Vec2>& p) {
    double L = 0.0;
    for (std::size_t i = 1; i < p.size(); ++i) L += (p[i] - p[i - 1]).norm();
    return L;
  };
  double scale = length_m / (2.0 * M_PI * (1.0 + aspect) / 2.0);
  std::vector<Vec2> pts;
  for (int iter = 0; iter < 6; ++iter) {
    pts = curve(scale);
    scale *= length_m / lengthOf(pts);
  }
  pts = curve(scale);
  // Move the start to the origin, heading +x.
  const Vec2 start = pts[0];
  const Vec2 dir = (pts[1] - pts[M - 1]).normalized();
  Mat2 R;
  R << dir.x(), dir.y(), -dir.y(), dir.x();  // rotates dir onto +x
  for (Vec2& p : pts) p = R * (p - start);
  pts.back() = Vec2::Zero();
  return makePath(pts, 0.25, true);
}

Path pathFromTrajectory(const std::vector<Vec2>& xy) {
  if (xy.size() < 2) throw std::invalid_argument("a path needs at least 2 points");
  std::size_t far = 0;
  for (std::size_t i = 1; i < xy.size(); ++i) {
    if ((xy[i] - xy[0]).norm() >= 1.0) {
      far = i;
      break;
    }
  }
  if (far == 0) throw std::invalid_argument("the path spans less than 1 m");
  const Vec2 dir = (xy[far] - xy[0]).normalized();
  Mat2 R;
  R << dir.x(), dir.y(), -dir.y(), dir.x();
  std::vector<Vec2> pts;
  for (const Vec2& p : xy) pts.push_back(R * (p - xy[0]));
  const bool closed = (pts.back() - pts.front()).norm() < 2.0;
  if (closed) pts.push_back(Vec2::Zero());
  Path out = makePath(pts, 0.25, closed);
  if (out.length() < 2.0) throw std::invalid_argument("the path is shorter than 2 m");
  return out;
}

}  // namespace skidvio::sim
