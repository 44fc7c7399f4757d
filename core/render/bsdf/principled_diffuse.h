// The Principled BSDF's diffuse (Burley 2012, "Physically Based Shading at Disney", B.1, in the
// form Cycles 3.4 evaluates it: kernel/closure/bsdf_principled_diffuse.h, components FULL):
//   f = albedo / pi * [ (1 - FL/2)(1 - FV/2) + RR (FL + FV + FL FV (RR - 1)) ],
//   FL = (1 - cos_i)^5, FV = (1 - cos_o)^5 (Schlick's weight), RR = roughness * (1 + wi.wo)
//   = 2 roughness (wi.h)^2: the Lambertian part darkened towards grazing angles plus the
// retro-reflection that grows with roughness. Expanded, it is Burley's
//   (1 + (FD90 - 1) FL)(1 + (FD90 - 1) FV) / pi with FD90 = 0.5 + 2 roughness (wi.h)^2.
// Symmetric in wi and wo (reciprocal); not energy-conserving at high roughness (as Cycles).
// Sampled by the cosine-weighted hemisphere, as Cycles. Blender's Diffuse BSDF stays LambertLobe.
#pragma once

#include "render/bsdf/lobe.h"
#include "render/bsdf/shading_context.h"

namespace morpho {

// Schlick's Fresnel weight (1 - cos)^5, clamped as Cycles' schlick_fresnel (bsdf_util.h).
inline float schlick_weight(float cos_theta) {
  const float m = std::clamp(1.0f - cos_theta, 0.0f, 1.0f);
  const float m2 = m * m;
  return m2 * m2 * m;
}

struct PrincipledDiffuseLobe {
  LobeTint albedo;
  float roughness = 0.5f;  // Blender's Roughness input, [0, 1], not squared

  static constexpr uint8_t kFlags = kLobeReflection | kLobeDiffuse;
  uint8_t flags() const { return kFlags; }
  LobeDomain domain() const { return albedo.domain; }
  // f cos_i / albedo: the lobe's shape, the same in every colour domain.
  float shape(Vec3 wo, Vec3 wi) const;
  void eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  bool sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const;
  float sample_weight(Vec3 wo, ShadingContext& ctx) const { return albedo.average(); }
};

}  // namespace morpho
