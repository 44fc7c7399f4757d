// The random numbers of one camera sample, by name (Cycles' PRNG_* dimensions,
// kernel/types.h): every decision a path makes reads its own named dimension, per bounce, so
// no two decisions share a sequence and no code does index arithmetic on dimensions.
#pragma once

#include <cmath>
#include <cstdint>
#include <numeric>

#include "base/math.h"
#include "render/sampling.h"

namespace morpho {

// Dimensions shared by every integrator: the camera sample's (Cycles' PRNG_FILTER_U/V,
// PRNG_LENS_U/V, PRNG_TIME; drawn by render/camera_sample.h) and its wavelengths. Lens and time
// are drawn only when the camera has an aperture / something moves, so a static pinhole render
// draws exactly what it drew before depth of field and motion blur existed. They sit at the top
// of the 16-bit range, far above the per-bounce dimensions below (path_dimension reaches them
// only past 10000 bounces; bounce caps stop far earlier).
inline constexpr uint32_t kFilmDimension = 0;              // 2D: position inside the pixel (unpermuted)
inline constexpr uint32_t kWavelengthDimension = 0xffffu;  // 1D: the sample's Hero wavelengths
inline constexpr uint32_t kLensDimension = 0xfffeu;        // 2D: point on the aperture
inline constexpr uint32_t kTimeDimension = 0xfffdu;        // 1D: time within the shutter
inline constexpr uint32_t kAmbientOcclusionDimension = 0xfffcu;  // 2D: the AO pass's ray at the camera's hit

// The path integrator's dimensions at each bounce (bounce 0 = the camera ray's hit).
enum class PathDimension : uint32_t {
  LightSelect,      // 1D: which light next-event estimation samples
  LightPoint,       // 2D: the point on that light
  BsdfLobe,         // 1D: which lobe of the BSDF continues the path
  BsdfDirection,    // 2D: the direction from that lobe (x also picks a dispersive wavelength)
  RussianRoulette,  // 1D: survival of the path at this vertex
  BsdfComponent,    // 1D: the event inside the lobe (reflect or refract)
  Count
};
inline constexpr uint32_t path_dimension(int bounce, PathDimension d) {
  return 1u + uint32_t(bounce) * uint32_t(PathDimension::Count) + uint32_t(d);
}

// The choice between passing through a transparent surface and scattering there, for a path's
// n-th transparent crossing (a range of its own: the bounce dimensions above keep their layout).
inline constexpr uint32_t transparent_dimension(int crossing) { return 0x80000000u + uint32_t(crossing); }

// The Whitted integrator's dimensions at each depth: one per light, then the world's cosine and
// glossy directions and the dispersion wavelength (the layout its images were pinned with).
enum class WhittedDimension : uint32_t { WorldCosine, WorldGlossy, Dispersion, Count };
inline constexpr uint32_t whitted_light_dimension(int depth, uint32_t light, uint32_t num_lights) {
  return 1u + uint32_t(depth) * (num_lights + uint32_t(WhittedDimension::Count)) + light;
}
inline constexpr uint32_t whitted_dimension(int depth, WhittedDimension d, uint32_t num_lights) {
  return whitted_light_dimension(depth, num_lights, num_lights) + uint32_t(d);
}

// Each dimension takes the pixel's R2 low-discrepancy points (well stratified in 2D for any
// count) in its own order: the sample index is permuted per (pixel, dimension) by an affine map
// modulo the sample count, and the points are shifted by a per-(pixel, dimension) rotation. The
// permutation keeps every dimension stratified over the pixel's samples while decorrelating
// dimensions (with one shared order, the wavelength of a sample would be tied to its position in
// the pixel and its point on a light).
//
// The permutation and rotation depend on (pixel seed, sample count, dimension) only, not on the
// sample index: the renderer takes a pixel through all its samples with one stream, so the
// stream keeps them for the first kCachedDimensions dimensions (bounces 0-9) and hashes each
// once per pixel instead of once per read (two splitmix64 finalisers and the multiplier's
// modulo, ~10 % of a diffuse room's render). The values are those of the formulas bit for bit.
// set_pixel() starts a pixel (and forgets the kept scrambles), so a read checks only whether
// its dimension is kept; the count's power-of-two mask is made there too (a read was ~37
// instructions with both checked per read, ~6 % of a diffuse room's render).
class SampleStream {
 public:
  uint32_t sample_index = 0;

  // The pixel's seed (sampling.h pixel_seed) and its sample count.
  void set_pixel(uint64_t seed, uint32_t count) {
    pixel_seed_ = seed;
    sample_count_ = count;
    masked_ = count > 1 && (count & (count - 1)) == 0;
    mask_ = count - 1;
    valid_1d_ = valid_2d_ = 0;
    // Every camera sample reads the film dimension, which is unpermuted: only its rotation is
    // kept, made here once per pixel (make_scramble's rotation of the same hash).
    film_rotation_ = rotation_of(mix_bits(pixel_seed_ ^ (uint64_t(kFilmDimension + 1) * k2dKey)));
  }
  uint64_t pixel_seed() const { return pixel_seed_; }
  uint32_t sample_count() const { return sample_count_; }

  Vec2 get(uint32_t dimension) const {
    if (dimension == kFilmDimension) return r2_sample(sample_index, film_rotation_);
    const Scramble& s = scramble(dimension, k2dKey, cache_2d_, valid_2d_);
    return r2_sample(permuted_index(s), s.rotation);
  }
  // A 1D dimension: the golden-ratio Kronecker sequence, permuted and rotated like get(). (R2's
  // x coordinate steps by 0.7549, almost 3/4: with hero wavelengths spaced 1/4 apart nearly the
  // same wavelengths would come back for tens of samples.)
  float get_1d(uint32_t dimension) const {
    const Scramble& s = scramble(dimension, k1dKey, cache_1d_, valid_1d_);
    // rotation.x = (h >> 40) 2^-24 is exact in float, so this is double(h >> 40) * 2^-24.
    const double v = double(s.rotation.x) + (permuted_index(s) + 1) * 0.6180339887498949;
    return float(fraction_of_non_negative(v));
  }
  Vec2 get(int bounce, PathDimension d) const { return get(path_dimension(bounce, d)); }
  float get_1d(int bounce, PathDimension d) const { return get_1d(path_dimension(bounce, d)); }

  static constexpr uint32_t kCachedDimensions = 64;

 private:
  static constexpr uint64_t k2dKey = 0x9e3779b97f4a7c15ull, k1dKey = 0xd1b54a32d192ed03ull;
  // What a (pixel, dimension) hash h gives every sample: the rotation ((h >> 40, (h >> 8) &
  // 0xffffff) x 2^-24), the affine map's offset (h >> 20) and its multiplier, odd and coprime
  // to the count (0 when the count is at most 1: no permutation).
  struct Scramble {
    uint64_t offset;
    uint64_t multiplier;
    Vec2 rotation;
  };
  static Vec2 rotation_of(uint64_t h) { return {float(h >> 40) * 0x1p-24f, float((h >> 8) & 0xffffffu) * 0x1p-24f}; }
  Scramble make_scramble(uint32_t dimension, uint64_t key) const {
    const uint64_t h = mix_bits(pixel_seed_ ^ (uint64_t(dimension + 1) * key));
    Scramble s{h >> 20, 0, rotation_of(h)};
    if (sample_count_ > 1) {
      uint64_t a = modulo(mix_bits(h)) | 1u;
      // A coprime multiplier makes the map a permutation (any odd one for a power of two).
      if (!masked_)
        while (std::gcd(a, uint64_t(sample_count_)) != 1) a += 2;
      s.multiplier = a;
    }
    return s;
  }
  const Scramble& scramble(uint32_t dimension, uint64_t key, Scramble* cache, uint64_t& valid) const {
    if (dimension >= kCachedDimensions) {
      uncached_ = make_scramble(dimension, key);
      return uncached_;
    }
    const uint64_t bit = uint64_t(1) << dimension;
    if (!(valid & bit)) {
      cache[dimension] = make_scramble(dimension, key);
      valid |= bit;
    }
    return cache[dimension];
  }
  // x mod sample_count (count > 1). For a power of two (the usual counts) a mask gives the same
  // value without a 64-bit division (~40 cycles).
  uint64_t modulo(uint64_t x) const { return masked_ ? x & mask_ : x % sample_count_; }
  uint32_t permuted_index(const Scramble& s) const {
    if (masked_) return uint32_t((uint64_t(sample_index) * s.multiplier + s.offset) & mask_);
    if (sample_count_ <= 1) return sample_index;
    return uint32_t((uint64_t(sample_index) * s.multiplier + s.offset) % sample_count_);
  }

  uint64_t pixel_seed_ = 0;
  uint32_t sample_count_ = 1;
  bool masked_ = false;  // sample_count_ a power of two above 1: modulo by mask_
  uint64_t mask_ = 0;
  Vec2 film_rotation_ = rotation_of(mix_bits(uint64_t(kFilmDimension + 1) * k2dKey));  // of pixel seed 0
  mutable uint64_t valid_1d_ = 0, valid_2d_ = 0;  // bit d: cache_*[d] holds this pixel's scramble
  mutable Scramble cache_1d_[kCachedDimensions], cache_2d_[kCachedDimensions];
  mutable Scramble uncached_;
};

}  // namespace morpho
