#pragma once
/// A deterministic procedural grey texture of surface coordinates (s, t) in
/// metres: a sum of value-noise octaves (hashed lattices, quintic
/// interpolation) from coarse to fine, each octave rotated and shifted so that
/// no two lattices line up and nothing repeats (KLT cannot alias onto a
/// period), passed through a soft contrast curve so that blobs get edges and
/// corners that FAST finds at every distance. Each octave fades out once its
/// cell is smaller than a few pixel footprints, so the far ground is averaged
/// rather than aliased (docs/simulator.md, "Rendered images").
#include <cstdint>
#include <vector>

namespace skidvio::sim {

struct TextureOptions {
  double coarsest_cell_m = 0.6;    ///< lattice spacing of the coarsest octave, m
  double finest_cell_m = 0.006;    ///< lattice spacing of the finest octave, m
  double octave_ratio = 1.93;      ///< spacing ratio between octaves (not 2: lattices never coincide)
  double amplitude_exponent = 0.0;  ///< octave amplitude ~ (cell / coarsest)^exponent
  double contrast_gain = 1.3;      ///< tanh gain on the normalized sum
  double fade_start_px = 3.0;      ///< an octave is complete while its cell spans this many footprints
  double fade_end_px = 1.5;        ///< and gone below this many
};

class ProceduralTexture {
 public:
  ProceduralTexture(std::uint64_t seed, const TextureOptions& options = {});

  /// Texture value in [-1, 1] at (s, t) (m, surface coordinates), low-passed
  /// for a pixel footprint of footprint_m (m on the surface; 0 = unfiltered).
  double value(double s, double t, double footprint_m) const;

 private:
  struct Octave {
    double inv_cell;        ///< 1/m
    double cell;            ///< m
    double cos_a, sin_a;    ///< rotation of the lattice
    double off_s, off_t;    ///< offset of the lattice, cells
    double amplitude;
    std::uint64_t key;
  };
  std::vector<Octave> octaves_;  ///< coarse to fine
  TextureOptions options_;
  double inv_norm_ = 1.0;
};

/// 64-bit mixing hash (splitmix64 finalizer): the renderer's only source of
/// per-lattice-point and per-landmark randomness, so every value is a pure
/// function of the seed and the position.
std::uint64_t mixHash(std::uint64_t x);

}  // namespace skidvio::sim
