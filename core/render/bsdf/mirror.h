// Perfect specular reflection with a Fresnel-weighted colour (Blender's Glossy BSDF at roughness
// 0, a smooth metal): a delta lobe, wi = reflect(wo, n), f_cos / pdf = F(tint, cos_o).
#pragma once

#include "render/bsdf/fresnel_tint.h"
#include "render/bsdf/shading_context.h"

namespace morpho {

struct MirrorLobe {
  FresnelTint color;

  static constexpr uint8_t kFlags = kLobeReflection | kLobeSpecular;
  uint8_t flags() const { return kFlags; }
  LobeDomain domain() const { return color.tint.domain; }
  void eval(Vec3, Vec3, ShadingContext&, BsdfValue&) const {}  // a delta: zero everywhere else
  float pdf(Vec3, Vec3) const { return 0.0f; }
  bool sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const;
  float sample_weight(Vec3 wo, ShadingContext& ctx) const { return color.average(wo.z); }
  // The reflected ray's factor (what Whitted follows deterministically).
  void reflectance(Vec3 wo, BsdfValue& out) const { color.add_to(out, wo.z, 1.0f); }
};

}  // namespace morpho
