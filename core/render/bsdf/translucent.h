// Blender's Translucent BSDF (Cycles 3.4 kernel/closure/bsdf_diffuse.h, bsdf_translucent_*): a
// Lambertian lobe on the far side of the surface, f = tint / pi for wi below the shading normal,
// sampled by the cosine-weighted hemisphere about -n. A diffuse transmission: it counts as a
// transmission bounce and files its light in the Diffuse passes, as Cycles' closure does
// (CLOSURE_IS_BSDF_DIFFUSE, LABEL_TRANSMIT | LABEL_DIFFUSE).
#pragma once

#include "render/bsdf/lobe.h"
#include "render/bsdf/shading_context.h"

namespace morpho {

struct TranslucentLobe {
  LobeTint tint;

  static constexpr uint8_t kFlags = kLobeTransmission | kLobeDiffuse;
  uint8_t flags() const { return kFlags; }
  LobeDomain domain() const { return tint.domain; }
  void eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  bool sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const;
  float sample_weight(Vec3 wo, ShadingContext& ctx) const { return tint.average(); }
};

}  // namespace morpho
