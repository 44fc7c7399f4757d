#include "render/bsdf/dielectric.h"

#include "optics/fresnel.h"
#include "render/bsdf/fresnel_tint.h"
#include "render/bsdf/microfacet.h"

namespace morpho {
namespace {

// The generalised half vector of a refraction pair (Walter et al. 2007 eq. 16), facing +Z.
Vec3 transmission_half(Vec3 wo, Vec3 wi, float eta) {
  Vec3 h = normalize(wo + wi * eta);
  return h.z < 0.0f ? -h : h;
}

}  // namespace

float DielectricLobe::fresnel(Vec3 wo) const { return fresnel_dielectric(wo.z, eta); }

float DielectricLobe::sample_weight(Vec3 wo, ShadingContext& ctx) const {
  const float fr = fresnel_dielectric(wo.z, eta);
  return transmission.scale * fr + (1.0f - fr) * transmission.average();
}

void DielectricLobe::eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const {
  if (smooth() || wo.z <= 0.0f || wi.z == 0.0f) return;
  if (wi.z > 0.0f) {  // reflection
    const Vec3 h = normalize(wo + wi);
    const float wo_h = dot(wo, h);
    if (wo_h <= 0.0f) return;
    const float fr = fresnel_dielectric(wo_h, eta);
    const float shape = ggx_d(h.z, alpha) * ggx_g1(wo.z, alpha) * ggx_g1(wi.z, alpha) / (4.0f * wo.z);
    add_principled_glass_reflection(f_cos, transmission, specular_tint, eta, wo_h, fr * shape * transmission.scale);
    return;
  }
  const Vec3 h = transmission_half(wo, wi, eta);
  const float wo_h = dot(wo, h), wi_h = dot(wi, h);
  if (wo_h <= 0.0f || wi_h >= 0.0f) return;  // back-facing microfacet
  const float fr = fresnel_dielectric(wo_h, eta);
  const float denom = wi_h + wo_h / eta;
  const float shape = ggx_d(h.z, alpha) * ggx_g1(wo.z, alpha) * ggx_g1(-wi.z, alpha) * std::abs(wi_h * wo_h) /
                      (wo.z * denom * denom);
  if (!(shape > 0.0f)) return;
  transmission.add_to(f_cos, (1.0f - fr) * shape);
}

float DielectricLobe::pdf(Vec3 wo, Vec3 wi) const {
  if (smooth() || wo.z <= 0.0f || wi.z == 0.0f) return 0.0f;
  if (wi.z > 0.0f) {
    const Vec3 h = normalize(wo + wi);
    const float wo_h = dot(wo, h);
    if (wo_h <= 0.0f) return 0.0f;
    return fresnel_dielectric(wo_h, eta) * ggx_visible_normal_pdf(wo, h, alpha) / (4.0f * wo_h);
  }
  const Vec3 h = transmission_half(wo, wi, eta);
  const float wo_h = dot(wo, h), wi_h = dot(wi, h);
  if (wo_h <= 0.0f || wi_h >= 0.0f) return 0.0f;
  const float denom = wi_h + wo_h / eta;
  // dh/dwi = |wi.h| / (wi.h + wo.h / eta)^2 (Walter et al. eq. 17 with the relative index).
  return (1.0f - fresnel_dielectric(wo_h, eta)) * ggx_visible_normal_pdf(wo, h, alpha) * std::abs(wi_h) / (denom * denom);
}

bool DielectricLobe::sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const {
  if (wo.z <= 0.0f) return false;
  if (smooth()) {
    const float fr = fresnel_dielectric(wo.z, eta);
    Vec3 wt;
    if (uc < fr || !refract(wo, Vec3(0.0f, 0.0f, 1.0f), eta, wt)) {
      s.wi = Vec3(-wo.x, -wo.y, wo.z);
      s.pdf = fr;
      s.flags = kLobeReflection | kLobeSpecular;
      add_principled_glass_reflection(f_cos, transmission, specular_tint, eta, wo.z, fr * transmission.scale);
    } else {
      s.wi = wt;
      s.pdf = 1.0f - fr;
      s.flags = kLobeTransmission | kLobeSpecular;
      transmission.add_to(f_cos, 1.0f - fr);
    }
    return s.pdf > 0.0f;
  }
  const Vec3 h = ggx_sample_visible_normal(wo, u, alpha);
  const float wo_h = dot(wo, h);
  if (wo_h <= 0.0f) return false;
  const float fr = fresnel_dielectric(wo_h, eta);
  Vec3 wt;
  if (uc < fr || !refract(wo, h, eta, wt)) {
    s.wi = reflect(wo, h);
    if (s.wi.z <= 0.0f) return false;
    s.flags = kLobeReflection | kLobeGlossy;
  } else {
    s.wi = wt;
    if (s.wi.z >= 0.0f) return false;
    s.flags = kLobeTransmission | kLobeGlossy;
  }
  s.pdf = pdf(wo, s.wi);
  if (!(s.pdf > 0.0f)) return false;
  eval(wo, s.wi, ctx, f_cos);
  return true;
}

}  // namespace morpho
