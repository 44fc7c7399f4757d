// Lambertian reflection, f = albedo / pi (Blender's Diffuse BSDF at roughness 0). Its albedo is
// RGB, grey or a reflectance spectrum (the spectral_diffuse element): the same lobe in three
// domains. Sampled by the cosine-weighted hemisphere (pdf = cos / pi), so its weight is the albedo.
#pragma once

#include "render/bsdf/lobe.h"
#include "render/bsdf/shading_context.h"

namespace morpho {

struct LambertLobe {
  LobeTint albedo;

  static constexpr uint8_t kFlags = kLobeReflection | kLobeDiffuse;
  uint8_t flags() const { return kFlags; }
  LobeDomain domain() const { return albedo.domain; }
  void eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  // uc is unused (one component).
  bool sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const;
  float sample_weight(Vec3 wo, ShadingContext& ctx) const { return albedo.average(); }
};

}  // namespace morpho
