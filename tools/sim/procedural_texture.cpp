#include "tools/sim/procedural_texture.h"

#include <algorithm>
#include <cmath>

namespace skidvio::sim {

std::uint64_t mixHash(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

namespace {

/// Uniform in [-1, 1] from a hash.
double lattice(std::uint64_t key, std::int64_t i, std::int64_t j) {
  const std::uint64_t h = mixHash(key ^ mixHash(static_cast<std::uint64_t>(i) * 0x632be59bd9b4e019ULL ^
                                                static_cast<std::uint64_t>(j)));
  return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

double quintic(double x) { return x * x * x * (x * (x * 6.0 - 15.0) + 10.0); }

}  // namespace

ProceduralTexture::ProceduralTexture(std::uint64_t seed, const TextureOptions& options) : options_(options) {
  double norm2 = 0.0;
  std::uint64_t state = mixHash(seed ^ 0x7465787475726531ULL);
  auto unit = [&state]() {
    state = mixHash(state);
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (double cell = options.coarsest_cell_m; cell >= options.finest_cell_m * 0.999;
       cell /= options.octave_ratio) {
    Octave o;
    o.cell = cell;
    o.inv_cell = 1.0 / cell;
    const double angle = 2.0 * M_PI * unit();
    o.cos_a = std::cos(angle);
    o.sin_a = std::sin(angle);
    o.off_s = 1000.0 * unit();
    o.off_t = 1000.0 * unit();
    o.amplitude = std::pow(cell / options.coarsest_cell_m, options.amplitude_exponent);
    o.key = mixHash(state ^ octaves_.size());
    norm2 += o.amplitude * o.amplitude;
    octaves_.push_back(o);
  }
  // A single value-noise octave has a standard deviation of about 0.35.
  inv_norm_ = 1.0 / (0.35 * std::sqrt(std::max(norm2, 1e-12)));
}

double ProceduralTexture::value(double s, double t, double footprint_m) const {
  double sum = 0.0;
  for (const Octave& o : octaves_) {
    double weight = 1.0;
    if (footprint_m > 0.0) {
      const double cells_px = o.cell / footprint_m;
      if (cells_px <= options_.fade_end_px) break;  // finer octaves fade even more
      if (cells_px < options_.fade_start_px)
        weight = (cells_px - options_.fade_end_px) / (options_.fade_start_px - options_.fade_end_px);
    }
    const double u = (o.cos_a * s + o.sin_a * t) * o.inv_cell + o.off_s;
    const double v = (-o.sin_a * s + o.cos_a * t) * o.inv_cell + o.off_t;
    const double fu = std::floor(u), fv = std::floor(v);
    const auto i = static_cast<std::int64_t>(fu), j = static_cast<std::int64_t>(fv);
    const double a = quintic(u - fu), b = quintic(v - fv);
    const double v00 = lattice(o.key, i, j), v10 = lattice(o.key, i + 1, j);
    const double v01 = lattice(o.key, i, j + 1), v11 = lattice(o.key, i + 1, j + 1);
    const double n = (v00 + (v10 - v00) * a) + ((v01 + (v11 - v01) * a) - (v00 + (v10 - v00) * a)) * b;
    sum += weight * o.amplitude * n;
  }
  return std::tanh(options_.contrast_gain * sum * inv_norm_);
}

}  // namespace skidvio::sim
