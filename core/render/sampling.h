// Random numbers and sample warps used by the integrator.
#pragma once

#include <cmath>
#include <cstdint>

#include "base/math.h"

namespace morpho {

// PCG32 (O'Neill 2014, pcg-random.org, "minimal C implementation"): small state, good quality.
class Pcg32 {
 public:
  Pcg32(uint64_t seed, uint64_t stream) {
    inc_ = (stream << 1u) | 1u;
    state_ = 0;
    next_u32();
    state_ += seed;
    next_u32();
  }
  uint32_t next_u32() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    const uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((-rot) & 31));
  }
  // Uniform in [0, 1): 24 random mantissa bits, never rounds up to 1.
  float next_float() { return float(next_u32() >> 8) * 0x1p-24f; }
  Vec2 next_2d() {
    const float a = next_float();
    return {a, next_float()};
  }

 private:
  uint64_t state_ = 0, inc_ = 0;
};

inline uint64_t mix_bits(uint64_t v) {  // splitmix64 finaliser, for decorrelated seeds
  v ^= v >> 31;
  v *= 0x7fb5d329728ea185ull;
  v ^= v >> 27;
  v *= 0x81dadef4bc2dd44dull;
  v ^= v >> 33;
  return v;
}

// The seed of one pixel's sample stream, from the user's seed, the frame and the pixel's index
// in the whole frame (y * width + x) only: never from the tile, thread or render region that
// traces the pixel, so a frame split into tiles (or rendered as Render Regions on several
// machines) draws exactly the samples of the whole-frame render, and a re-run the same ones.
// mix_bits(0) = 0: frame 0 keeps the pattern renders had before the frame was part of the seed.
inline uint64_t pixel_seed(uint32_t seed, int32_t frame, uint64_t pixel) {
  const uint64_t frame_key = mix_bits(uint64_t(uint32_t(frame)) * 0x9e3779b97f4a7c15ull);
  return mix_bits(pixel ^ (uint64_t(seed) << 40) ^ frame_key);
}

// Roberts' R2 low-discrepancy sequence with a per-pixel Cranley-Patterson rotation: well
// stratified in 2D for any number of samples (light and world sampling dimensions).
// x - floor(x) for 0 <= x < 2^63: there truncation is floor, and the baseline x86-64 build
// (no SSE4.1 roundsd) truncates in two instructions where std::floor takes about ten.
inline double fraction_of_non_negative(double x) { return x - double(int64_t(x)); }

// rotation in [0, 1), so both coordinates are non-negative before their fraction is taken.
inline Vec2 r2_sample(uint32_t index, Vec2 rotation) {
  constexpr double g = 1.32471795724474602596;  // plastic number
  const double x = rotation.x + (index + 1) * (1.0 / g);
  const double y = rotation.y + (index + 1) * (1.0 / (g * g));
  return {float(fraction_of_non_negative(x)), float(fraction_of_non_negative(y))};
}

// Shirley-Chiu concentric map of the unit square to the unit disk (area preserving).
inline Vec2 sample_uniform_disk(Vec2 u) {
  const float a = 2.0f * u.x - 1.0f, b = 2.0f * u.y - 1.0f;
  if (a == 0.0f && b == 0.0f) return {0.0f, 0.0f};
  float r, phi;
  if (std::abs(a) > std::abs(b)) {
    r = a;
    phi = (kPi / 4.0f) * (b / a);
  } else {
    r = b;
    phi = (kPi / 2.0f) - (kPi / 4.0f) * (a / b);
  }
  return {r * std::cos(phi), r * std::sin(phi)};
}

// Cosine-weighted hemisphere around +Z; pdf = cos(theta) / pi.
inline Vec3 sample_cosine_hemisphere(Vec2 u) {
  const Vec2 d = sample_uniform_disk(u);
  return {d.x, d.y, safe_sqrt(1.0f - d.x * d.x - d.y * d.y)};
}

}  // namespace morpho
