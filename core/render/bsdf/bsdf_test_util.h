// Test-only helpers shared by the BSDF tests: a shading context without spectral work and a
// shading point at the origin facing +Z.
#pragma once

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

}  // namespace morpho::test
