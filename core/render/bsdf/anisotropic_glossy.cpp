#include "render/bsdf/anisotropic_glossy.h"

#include "render/bsdf/microfacet.h"
#include "render/material.h"

namespace morpho {

void principled_anisotropic_alphas(float alpha, float anisotropic, float& alpha_x, float& alpha_y) {
  const float aspect = std::sqrt(std::max(1.0f - clamp(anisotropic, 0.0f, 1.0f) * 0.9f, 0.0f));
  alpha_x = clamp(alpha / aspect, kMinGlossyAlpha, 1.0f);
  alpha_y = clamp(alpha * aspect, kMinGlossyAlpha, 1.0f);
}

void AnisotropicGlossyLobe::eval(Vec3 wo_s, Vec3 wi_s, ShadingContext& ctx, BsdfValue& f_cos) const {
  const Vec3 wo = to_tangent(wo_s), wi = to_tangent(wi_s);
  if (wo.z <= 0.0f || wi.z <= 0.0f) return;
  const Vec3 h = normalize(wo + wi);
  const float shape = ggx_d_aniso(h, alpha_x, alpha_y) * ggx_g1_aniso(wo, alpha_x, alpha_y) *
                      ggx_g1_aniso(wi, alpha_x, alpha_y) / (4.0f * wo.z);
  if (!(shape > 0.0f)) return;
  color.add_to(f_cos, dot(wi, h), shape);
}

float AnisotropicGlossyLobe::pdf(Vec3 wo, Vec3 wi) const {
  return ggx_visible_reflection_pdf_aniso(to_tangent(wo), to_tangent(wi), alpha_x, alpha_y);
}

bool AnisotropicGlossyLobe::sample(Vec3 wo_s, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const {
  const Vec3 wo = to_tangent(wo_s);
  if (wo.z <= 0.0f) return false;
  const Vec3 h = ggx_sample_visible_normal_aniso(wo, u, alpha_x, alpha_y);
  const Vec3 wi = reflect(wo, h);
  if (wi.z <= 0.0f) return false;  // reflected below the surface: no sample (energy lost, as in Cycles)
  s.pdf = ggx_visible_reflection_pdf_aniso(wo, wi, alpha_x, alpha_y);
  s.wi = from_tangent(wi);
  s.flags = kFlags;
  if (!(s.pdf > 0.0f)) return false;
  eval(wo_s, s.wi, ctx, f_cos);
  return true;
}

}  // namespace morpho
