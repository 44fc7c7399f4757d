// The Principled BSDF's transmission as Cycles 3.4 builds it (svm_closure.h, principled
// "use single-scatter GGX" branch, the default GGX distribution): two microfacet closures on a
// dielectric interface, weighted by the Fresnel term at the shading normal,
//   reflection: F(n.wo) * GGX reflection, alpha_r = Roughness^2, coloured by Cycles' principled
//               Fresnel blend cspec0 (1 - FH(wi.h)) + FH with cspec0 = lerp(1, tint, Specular
//               Tint) (interpolate_fresnel_color, bsdf_util.h): white without Specular Tint;
//   refraction: (1 - F(n.wo)) * tint * GGX refraction (Walter et al. 2007 eq. 21, with Cycles'
//               eta^2 in the Jacobian and no 1/eta^2 radiance factor, as DielectricLobe),
//               alpha_t = (1 - (1 - Roughness)(1 - Transmission Roughness))^2.
// Sampling picks the event with probability proportional to its weight, then a visible normal of
// that event's roughness (Heitz 2018); pdf = P_event * the event's density.
#pragma once

#include "render/bsdf/lobe.h"
#include "render/bsdf/shading_context.h"

namespace morpho {

struct PrincipledGlassLobe {
  LobeTint transmission;   // colours the refracted light; its scale weights both events
  float eta = 1.45f;       // n_transmitted / n_incident on wo's side
  float alpha_r = 0.25f;   // reflection GGX alpha (>= kMinGlossyAlpha)
  float alpha_t = 0.25f;   // refraction GGX alpha (>= kMinGlossyAlpha)
  float specular_tint = 0.0f;  // the Principled BSDF's Specular Tint: how much the tint colours the reflection

  static constexpr uint8_t kFlags = kLobeReflection | kLobeTransmission | kLobeGlossy;
  uint8_t flags() const { return kFlags; }
  LobeDomain domain() const { return transmission.domain; }
  void eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  // uc chooses reflection or refraction.
  bool sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const;
  float sample_weight(Vec3 wo, ShadingContext& ctx) const;
  // Probability of sampling the reflection at wo.
  float reflection_probability(Vec3 wo) const;
};

}  // namespace morpho
