// Anisotropic GGX reflection with a Fresnel-weighted colour: the Principled BSDF's specular with
// Anisotropic > 0 (Cycles 3.4's CLOSURE_BSDF_MICROFACET_GGX_FRESNEL_ID with alpha_x != alpha_y,
// bsdf_microfacet.h), and Blender's Anisotropic BSDF.
//   f cos_i = F(wi.h) D(h) G1(wo) G1(wi) / (4 cos_o),
//   D = 1 / (pi ax ay (hx^2 / ax^2 + hy^2 / ay^2 + hz^2)^2), G1 Smith with the projected roughness
// (microfacet.h ggx_d_aniso, ggx_g1_aniso), x along the tangent. Cycles' Principled mapping
// (svm_closure.h): aspect = sqrt(1 - 0.9 anisotropic), ax = r^2 / aspect, ay = r^2 aspect, both
// clamped to 1 (bsdf_microfacet_ggx_fresnel_setup); the tangent rotated about N by
// Anisotropic Rotation x 2 pi and projected onto the shading plane (make_orthonormals_tangent).
// Sampled from the anisotropic visible normals (Heitz 2018).
#pragma once

#include "render/bsdf/fresnel_tint.h"
#include "render/bsdf/shading_context.h"

namespace morpho {

struct AnisotropicGlossyLobe {
  FresnelTint color;
  float alpha_x = 0.25f, alpha_y = 0.25f;  // along and across the tangent (>= kMinGlossyAlpha)
  // The tangent in the shading frame's tangent plane: (cos, sin) of its angle from the frame's s.
  float tangent_cos = 1.0f, tangent_sin = 0.0f;

  static constexpr uint8_t kFlags = kLobeReflection | kLobeGlossy;
  uint8_t flags() const { return kFlags; }
  LobeDomain domain() const { return color.tint.domain; }
  // A direction of the shading frame in the lobe's own frame (x the tangent) and back.
  Vec3 to_tangent(Vec3 v) const { return {tangent_cos * v.x + tangent_sin * v.y, -tangent_sin * v.x + tangent_cos * v.y, v.z}; }
  Vec3 from_tangent(Vec3 v) const { return {tangent_cos * v.x - tangent_sin * v.y, tangent_sin * v.x + tangent_cos * v.y, v.z}; }
  void eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  bool sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const;
  float sample_weight(Vec3 wo, ShadingContext& ctx) const { return color.average(wo.z); }
};

// Cycles 3.4's Principled roughness pair from Blender's alpha = Roughness^2 and Anisotropic.
void principled_anisotropic_alphas(float alpha, float anisotropic, float& alpha_x, float& alpha_y);

}  // namespace morpho
