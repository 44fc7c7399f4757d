#include "render/bsdf/principled_glass.h"

#include "optics/fresnel.h"
#include "render/bsdf/fresnel_tint.h"
#include "render/bsdf/microfacet.h"

namespace morpho {
namespace {

// The generalised half vector of a refraction pair (Walter et al. 2007 eq. 16), facing +Z.
Vec3 refraction_half(Vec3 wo, Vec3 wi, float eta) {
  const Vec3 h = normalize(wo + wi * eta);
  return h.z < 0.0f ? -h : h;
}

}  // namespace

float PrincipledGlassLobe::reflection_probability(Vec3 wo) const {
  const float fr = fresnel_dielectric(std::max(wo.z, 0.0f), eta);
  const float r = fr * transmission.scale, t = (1.0f - fr) * transmission.average();
  return r + t > 0.0f ? r / (r + t) : 1.0f;
}

float PrincipledGlassLobe::sample_weight(Vec3 wo, ShadingContext& ctx) const {
  const float fr = fresnel_dielectric(std::max(wo.z, 0.0f), eta);
  return transmission.scale * fr + (1.0f - fr) * transmission.average();
}

void PrincipledGlassLobe::eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const {
  if (wo.z <= 0.0f || wi.z == 0.0f) return;
  const float fr = fresnel_dielectric(wo.z, eta);
  if (wi.z > 0.0f) {
    float cos_h;
    const float shape = ggx_reflection_shape(wo, wi, alpha_r, cos_h);
    if (shape > 0.0f) {
      add_principled_glass_reflection(f_cos, transmission, specular_tint, eta, dot(wi, normalize(wo + wi)),
                                      fr * shape * transmission.scale);
    }
    return;
  }
  const Vec3 h = refraction_half(wo, wi, eta);
  const float wo_h = dot(wo, h), wi_h = dot(wi, h);
  if (wo_h <= 0.0f || wi_h >= 0.0f) return;  // back-facing microfacet
  const float denom = wi_h + wo_h / eta;
  const float shape = ggx_d(h.z, alpha_t) * ggx_g1(wo.z, alpha_t) * ggx_g1(-wi.z, alpha_t) * std::abs(wi_h * wo_h) /
                      (wo.z * denom * denom);
  if (shape > 0.0f) transmission.add_to(f_cos, (1.0f - fr) * shape);
}

float PrincipledGlassLobe::pdf(Vec3 wo, Vec3 wi) const {
  if (wo.z <= 0.0f || wi.z == 0.0f) return 0.0f;
  const float pr = reflection_probability(wo);
  if (wi.z > 0.0f) return pr * ggx_visible_reflection_pdf(wo, wi, alpha_r);
  const Vec3 h = refraction_half(wo, wi, eta);
  const float wo_h = dot(wo, h), wi_h = dot(wi, h);
  if (wo_h <= 0.0f || wi_h >= 0.0f) return 0.0f;
  const float denom = wi_h + wo_h / eta;
  // dh/dwi = |wi.h| / (wi.h + wo.h / eta)^2 (Walter et al. eq. 17 with the relative index).
  return (1.0f - pr) * ggx_visible_normal_pdf(wo, h, alpha_t) * std::abs(wi_h) / (denom * denom);
}

bool PrincipledGlassLobe::sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const {
  if (wo.z <= 0.0f) return false;
  if (uc < reflection_probability(wo)) {
    const Vec3 h = ggx_sample_visible_normal(wo, u, alpha_r);
    s.wi = reflect(wo, h);
    if (s.wi.z <= 0.0f) return false;
    s.flags = kLobeReflection | kLobeGlossy;
  } else {
    const Vec3 h = ggx_sample_visible_normal(wo, u, alpha_t);
    if (dot(wo, h) <= 0.0f || !refract(wo, h, eta, s.wi)) return false;  // total internal reflection: lost, as Cycles
    if (s.wi.z >= 0.0f) return false;
    s.flags = kLobeTransmission | kLobeGlossy;
  }
  s.pdf = pdf(wo, s.wi);
  if (!(s.pdf > 0.0f)) return false;
  eval(wo, s.wi, ctx, f_cos);
  return true;
}

}  // namespace morpho
