// A small direct-mapped cache of Jakob–Hanika coefficients by exact RGB, for per-hit upsampling
// of texture colours in spectral work (render/spectral_sample.h). The table lookup is a pure
// function of the RGB's bits, so a hit returns exactly what the lookup would (the cache changes
// no value, only the time): a texture seen through Closest filtering, a flat region of a
// texture or an unfiltered 8-bit image gives the same RGB at many hits; a bilinear-filtered
// gradient mostly does not (docs/PERFORMANCE.md, "Per-hit upsampling").
//
// One per thread (it is not synchronised); no allocation after construction.
#pragma once

#include <array>
#include <bit>
#include <cstdint>

#include "base/rgb.h"
#include "color/sigmoid_polynomial.h"
#include "color/upsampling_jakob_hanika.h"

namespace morpho {

class JakobHanikaCache {
 public:
  static constexpr int kEntries = 1024;  // 24 KiB; a power of two (the index is a mask)

  explicit JakobHanikaCache(const JakobHanikaTable& table = JakobHanikaTable::srgb()) : table_(&table) {}

  // The table's coefficients of a reflectance RGB (JakobHanikaTable::lookup: clamped to [0, 1],
  // NaN as 0), from the cache when this exact RGB was looked up last in its entry.
  SigmoidPolynomial coefficients(Rgb rgb) {
    const uint32_t r = std::bit_cast<uint32_t>(rgb.r), g = std::bit_cast<uint32_t>(rgb.g), b = std::bit_cast<uint32_t>(rgb.b);
    Entry& e = entries_[index(r, g, b)];
    if (e.valid && e.r == r && e.g == g && e.b == b) {
      ++hits_;
      return e.coefficients;
    }
    ++misses_;
    e = Entry{r, g, b, true, table_->lookup(rgb)};
    return e.coefficients;
  }

  uint64_t hits() const { return hits_; }
  uint64_t misses() const { return misses_; }

 private:
  struct Entry {
    uint32_t r = 0, g = 0, b = 0;
    bool valid = false;
    SigmoidPolynomial coefficients;
  };
  static uint32_t index(uint32_t r, uint32_t g, uint32_t b) {
    // Multiplicative hashing of the three bit patterns (neighbouring colours differ in the low
    // mantissa bits, so those must reach the index too).
    const uint32_t h = (r * 0x9E3779B1u) ^ (g * 0x85EBCA77u) ^ (b * 0xC2B2AE3Du);
    return (h ^ (h >> 15)) & uint32_t(kEntries - 1);
  }

  const JakobHanikaTable* table_;
  std::array<Entry, kEntries> entries_{};
  uint64_t hits_ = 0, misses_ = 0;
};

}  // namespace morpho
