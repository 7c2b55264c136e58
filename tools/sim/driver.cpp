#include "tools/sim/driver.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace skidvio::sim {

namespace {
constexpr double kDeg = M_PI / 180.0;
double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }
}  // namespace

std::vector<Maneuver> parseScript(const std::string& text) {
  std::vector<Maneuver> out;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ';')) {
    std::istringstream in(item);
    std::string word;
    if (!(in >> word)) continue;
    std::vector<double> a;
    double x;
    while (in >> x) a.push_back(x);
    if (!in.eof()) throw std::invalid_argument("script item '" + item + "': arguments must be numbers");
    auto need = [&](std::size_t lo, std::size_t hi, const char* usage) {
      if (a.size() < lo || a.size() > hi)
        throw std::invalid_argument("script item '" + item + "': expected '" + usage + "'");
    };
    auto positive = [&](double v, const char* what) {
      if (!(v > 0.0)) throw std::invalid_argument("script item '" + item + "': " + what + " must be positive");
    };
    Maneuver m;
    if (word == "stop") {
      need(1, 1, "stop SECONDS");
      positive(a[0], "the duration");
      m.kind = ManeuverKind::kStop;
      m.duration_s = a[0];
    } else if (word == "straight") {
      need(2, 2, "straight METRES SPEED");
      positive(a[0], "the distance");
      positive(a[1], "the speed");
      m.kind = ManeuverKind::kStraight;
      m.distance_m = a[0];
      m.speed_mps = a[1];
    } else if (word == "arc") {
      need(3, 3, "arc RADIUS DEGREES SPEED");
      positive(a[0], "the radius");
      positive(a[2], "the speed");
      m.kind = ManeuverKind::kArc;
      m.radius_m = a[0];
      m.angle_rad = a[1] * kDeg;
      m.speed_mps = a[2];
    } else if (word == "spin") {
      need(2, 2, "spin DEGREES RATE_DEG_PER_S");
      positive(a[1], "the rate");
      m.kind = ManeuverKind::kSpin;
      m.angle_rad = a[0] * kDeg;
      m.rate_radps = a[1] * kDeg;
    } else if (word == "loop" || word == "follow") {
      need(1, 3, "loop|follow SPEED [STOPS [SPINS]]");
      positive(a[0], "the speed");
      m.kind = word == "loop" ? ManeuverKind::kLoop : ManeuverKind::kFollow;
      m.speed_mps = a[0];
      m.stops = a.size() > 1 ? static_cast<int>(a[1]) : 0;
      m.spins = a.size() > 2 ? static_cast<int>(a[2]) : 0;
      if (m.stops < 0 || m.spins < 0) throw std::invalid_argument("script item '" + item + "': negative count");
    } else if (word == "align") {
      need(0, 0, "align");
      m.kind = ManeuverKind::kAlign;
    } else {
      throw std::invalid_argument("unknown script item '" + word +
                                  "' (valid: stop, straight, arc, spin, loop, follow, align)");
    }
    out.push_back(m);
  }
  if (out.empty()) throw std::invalid_argument("the script is empty");
  return out;
}

Driver::Driver(std::vector<Maneuver> script, const DriverOptions& options, Path loop_path, Path follow_path)
    : script_(std::move(script)), o_(options), loop_path_(std::move(loop_path)), follow_path_(std::move(follow_path)) {}

void Driver::begin(const DriverInput& in) {
  started_ = true;
  t0_ = in.t;
  distance_ = 0.0;
  turned_ = 0.0;
  last_yaw_ = in.yaw;
  last_p_ = in.p;
  closest_ = 0;
  next_event_ = 0;
  event_phase_ = 0;
}

DriveTarget Driver::spinToward(double remaining, double rate, bool& done) const {
  // Brake so the turn ends near the target: v^2 = 2 a d, minus the command lag.
  const double brake = std::sqrt(2.0 * o_.max_angular_acc * std::abs(remaining));
  const double w = std::min({rate, brake, 3.0 * std::abs(remaining)});
  done = std::abs(remaining) < 0.3 * kDeg;
  DriveTarget t;
  t.w = remaining > 0 ? w : -w;
  return t;
}

DriveTarget Driver::followPath(const Path& path, const Maneuver& m, const DriverInput& in, bool& done) {
  done = false;
  const double L = path.length();
  // Events (stops, spins) spread evenly along the path.
  const int events = m.stops + m.spins;
  if (event_phase_ == 1) {
    if (in.t - event_t0_ >= o_.stop_duration_s) event_phase_ = 0;
    return DriveTarget{};
  }
  if (event_phase_ == 2) {
    bool spun = false;
    DriveTarget t = spinToward(2.0 * M_PI - event_turned_, o_.spin_rate_radps, spun);
    if (spun) event_phase_ = 0;
    return t;
  }
  // Closest point, searched forward in a window (paths may cross themselves).
  const std::size_t n = path.points.size();
  std::size_t best = closest_;
  double best_d = (path.points[closest_] - in.p).squaredNorm();
  for (std::size_t i = closest_; i < n && path.s[i] < path.s[closest_] + 8.0; ++i) {
    const double d = (path.points[i] - in.p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  closest_ = best;
  const double s_here = path.s[closest_];
  if (next_event_ < events && s_here >= L * (next_event_ + 1) / (events + 1)) {
    // Alternate stops and spins while both remain.
    const int stops_left = m.stops - (next_event_ + 1) / 2;
    const bool spin = (next_event_ % 2 == 1 && m.spins > next_event_ / 2) || stops_left <= 0;
    ++next_event_;
    event_phase_ = spin ? 2 : 1;
    event_t0_ = in.t;
    event_turned_ = 0.0;
    return DriveTarget{};
  }
  const double remaining = L - s_here;
  const double lookahead = o_.lookahead_min_m + o_.lookahead_gain_s * std::abs(in.speed);
  const Vec2 goal = path.at(std::min(L, s_here + lookahead));
  const double c = std::cos(in.yaw), s = std::sin(in.yaw);
  const Vec2 d = goal - in.p;
  const double x_r = c * d.x() + s * d.y();
  const double y_r = -s * d.x() + c * d.y();
  const double dist = std::max(std::hypot(x_r, y_r), 1e-3);
  // Along-track distance to the end, signed (negative once passed).
  const Vec2 end = path.points.back();
  const Vec2 de = end - in.p;
  const double to_end = c * de.x() + s * de.y();
  if (remaining < 0.5 && (to_end < 0.01 || de.norm() < 0.01)) {
    done = true;
    return DriveTarget{};
  }
  const double kappa = 2.0 * y_r / (dist * dist);
  double v = m.speed_mps;
  if (std::abs(kappa) > 1e-6) v = std::min(v, std::sqrt(o_.max_lateral_acc / std::abs(kappa)));
  if (remaining < 3.0 * lookahead) v = std::min(v, std::sqrt(2.0 * 0.5 * o_.max_linear_acc * std::max(to_end, 0.0)) + 0.02);
  if (x_r < 0.0) v = std::min(v, 0.2);  // goal behind: turn first
  DriveTarget t;
  t.v = v;
  t.w = std::clamp(v * kappa, -1.2, 1.2);
  return t;
}

DriveTarget Driver::update(const DriverInput& in) {
  while (index_ < script_.size()) {
    if (!started_) begin(in);
    const Maneuver& m = script_[index_];
    // Progress since the last knot.
    const double dyaw = wrapAngle(in.yaw - last_yaw_);
    turned_ += dyaw;
    if (event_phase_ == 2) event_turned_ += dyaw;
    distance_ += (in.p - last_p_).norm();
    last_yaw_ = in.yaw;
    last_p_ = in.p;
    bool done = false;
    DriveTarget t;
    switch (m.kind) {
      case ManeuverKind::kStop:
        done = in.t - t0_ >= m.duration_s;
        break;
      case ManeuverKind::kStraight:
        t.v = m.speed_mps;
        done = distance_ >= m.distance_m;
        break;
      case ManeuverKind::kArc: {
        t.v = m.speed_mps;
        t.w = (m.angle_rad >= 0 ? 1.0 : -1.0) * m.speed_mps / m.radius_m;
        done = std::abs(turned_) >= std::abs(m.angle_rad);
        break;
      }
      case ManeuverKind::kSpin:
        t = spinToward(m.angle_rad - turned_, m.rate_radps, done);
        break;
      case ManeuverKind::kLoop:
        t = followPath(loop_path_, m, in, done);
        break;
      case ManeuverKind::kFollow:
        t = followPath(follow_path_, m, in, done);
        break;
      case ManeuverKind::kAlign: {
        t = spinToward(wrapAngle(-in.yaw), o_.spin_rate_radps, done);
        if (in.t - t0_ > 20.0) done = true;
        break;
      }
    }
    if (!done) return t;
    ++index_;
    started_ = false;
  }
  DriveTarget t;
  t.finished = true;
  return t;
}

}  // namespace skidvio::sim
