// GGX microfacet reflection (Walter et al. 2007) with a Fresnel-weighted colour: Blender's Glossy
// BSDF (GGX), a metal's specular (Schlick F0) and the dielectric coat of the Principled BSDF.
// f = F(wo.h) D(h) G1(wo) G1(wi) / (4 cos_o cos_i); sampled from the visible normals (Heitz 2018).
#pragma once

#include "render/bsdf/fresnel_tint.h"
#include "render/bsdf/shading_context.h"

namespace morpho {

struct GlossyLobe {
  FresnelTint color;
  float alpha = 0.25f;  // >= kMinGlossyAlpha (smoother lobes are MirrorLobes)

  static constexpr uint8_t kFlags = kLobeReflection | kLobeGlossy;
  uint8_t flags() const { return kFlags; }
  LobeDomain domain() const { return color.tint.domain; }
  void eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  bool sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const;
  float sample_weight(Vec3 wo, ShadingContext& ctx) const { return color.average(wo.z); }
};

}  // namespace morpho
