#pragma once
// Reproducible randomness: a counter-based SplitMix64 stream per (seed, stream id), so that results
// depend on the seed and on which cell or chain draws, never on thread scheduling (pbrt-v4 rng.h).

#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/types.h"

namespace condor {

/// SplitMix64's output function: a bijective 64-bit mixer.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// A SplitMix64 stream. Two streams of the same seed with different ids are independent for all
/// practical purposes; advance() skips ahead in O(1).
class Rng {
 public:
  static constexpr std::uint64_t kGamma = 0x9e3779b97f4a7c15ULL;

  explicit Rng(std::uint64_t seed = 0, std::uint64_t stream = 0)
      : state_(mix64(seed ^ mix64(stream + kGamma)) ^ mix64(stream)) {}

  std::uint64_t next_u64() {
    state_ += kGamma;
    return mix64(state_);
  }

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  /// Skip n draws.
  void advance(std::uint64_t n) { state_ += n * kGamma; }

  /// The whole generator state, for checkpoints.
  std::uint64_t state() const { return state_; }
  void set_state(std::uint64_t s) { state_ = s; }

 private:
  std::uint64_t state_;
};

/// A direction uniformly distributed on the unit sphere (Archimedes: z uniform in [-1, 1]).
inline Vec3 uniform_on_sphere(Rng& rng) {
  const double z = 2.0 * rng.uniform() - 1.0;
  const double phi = 2.0 * std::numbers::pi * rng.uniform();
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

}  // namespace condor
