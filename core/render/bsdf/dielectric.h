// A dielectric interface, smooth or rough (Blender's Glass BSDF): Fresnel-weighted reflection
// plus tinted refraction. The tint colours the refracted light only (the reflection is grey).
//   smooth (alpha = 0): two delta events, reflection with probability F(cos_o), refraction with
//     1 - F (total internal reflection: F = 1);
//   rough: GGX reflection and transmission, Walter et al. 2007 eq. 20-21, with the generalised
//     half vector h ~ wo + eta wi; sampled from the visible normals (Heitz 2018) and the Fresnel
//     term at wo.h chooses the event (pbrt-v4 DielectricBxDF).
// Transmission is not divided by eta^2 (the radiance compression at a boundary): like Cycles,
// entering and leaving a closed object cancel, and f cos integrates to at most 1 (white furnace).
#pragma once

#include "render/bsdf/lobe.h"
#include "render/bsdf/shading_context.h"

namespace morpho {

struct DielectricLobe {
  LobeTint transmission;  // colours the refracted light; its scale weights both events
  float eta = 1.45f;      // n_transmitted / n_incident on wo's side
  float alpha = 0.0f;     // 0: smooth
  // The Principled BSDF's Specular Tint on its (smooth) glass: the reflection coloured as
  // add_principled_glass_reflection (fresnel_tint.h); 0 for the Glass BSDF (white reflection).
  float specular_tint = 0.0f;

  // An index-matched interface (eta = 1) is no interface: every microfacet refracts wo straight
  // on, where the rough lobe's half vector wo + eta wi vanishes; it is passed as the smooth one.
  bool smooth() const { return alpha < kMinGlossyAlpha || std::abs(eta - 1.0f) < kIndexMatched; }
  static constexpr float kIndexMatched = 1e-4f;
  uint8_t flags() const {
    return kLobeReflection | kLobeTransmission | (smooth() ? kLobeSpecular : kLobeGlossy);
  }
  LobeDomain domain() const { return transmission.domain; }
  void eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  // uc chooses reflection or refraction.
  bool sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const;
  float sample_weight(Vec3 wo, ShadingContext& ctx) const;

  // Smooth only: the two deterministic branches Whitted follows. Returns the Fresnel reflectance
  // (reflection factor is fr * scale, grey); refracted is false on total internal reflection.
  float fresnel(Vec3 wo) const;
};

}  // namespace morpho
