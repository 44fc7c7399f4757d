// Test-only helpers shared by the BSDF tests: a shading context without spectral work and a
// shading point at the origin facing +Z.
#pragma once

#include <cstdint>
#include <cstring>

#include "render/bsdf/lobe.h"
#include "render/bsdf/shading_context.h"
#include "render/spectral_sample.h"
#include "render/surface_point.h"

namespace morpho::test {

struct Inactive {
  SpectralSample sample{nullptr};
  ShadingContext ctx{sample, nullptr};
};

inline SurfacePoint point_facing(Vec3 wo) {
  SurfacePoint sp;
  sp.ng = sp.ns = Vec3(0.0f, 0.0f, 1.0f);
  sp.wo = normalize(wo);
  return sp;
}

// A float's bits, for bit-for-bit comparisons (signed zeros and NaN payloads included).
inline uint32_t float_bits(float x) {
  uint32_t b;
  std::memcpy(&b, &x, 4);
  return b;
}

// Two BSDF values with the same RGB, grey and domain bits (the spectral values are not compared).
inline bool same_bits(const BsdfValue& a, const BsdfValue& b) {
  return float_bits(a.rgb.r) == float_bits(b.rgb.r) && float_bits(a.rgb.g) == float_bits(b.rgb.g) &&
         float_bits(a.rgb.b) == float_bits(b.rgb.b) && float_bits(a.grey) == float_bits(b.grey) && a.has_spectral == b.has_spectral;
}

}  // namespace morpho::test
