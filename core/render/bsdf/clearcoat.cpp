#include "render/bsdf/clearcoat.h"

#include "optics/fresnel.h"
#include "render/bsdf/microfacet.h"

namespace morpho {

float ClearcoatLobe::shape(Vec3 wo, Vec3 wi) const {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  const Vec3 h = normalize(wo + wi);
  const float g = ggx_g1(wo.z, kClearcoatMaskingAlpha) * ggx_g1(wi.z, kClearcoatMaskingAlpha);
  return fresnel_dielectric(dot(wi, h), kClearcoatIor) * gtr1_d(h.z, alpha) * g / (4.0f * wo.z);
}

void ClearcoatLobe::eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const {
  if (tilted) {
    const Frame coat = Frame::from_normal(normal);
    wo = coat.to_local(wo);
    wi = coat.to_local(wi);
  }
  const float s = shape(wo, wi);
  if (s > 0.0f) weight.add_to(f_cos, s);
}

float ClearcoatLobe::pdf(Vec3 wo, Vec3 wi) const {
  if (tilted) {
    const Frame coat = Frame::from_normal(normal);
    wo = coat.to_local(wo);
    wi = coat.to_local(wi);
  }
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  const Vec3 h = normalize(wo + wi);
  const float wo_h = dot(wo, h);
  return wo_h > 0.0f ? gtr1_d(h.z, alpha) * h.z / (4.0f * wo_h) : 0.0f;
}

bool ClearcoatLobe::sample(Vec3 wo_s, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const {
  const Frame coat = Frame::from_normal(normal);
  const Vec3 wo = tilted ? coat.to_local(wo_s) : wo_s;
  if (wo.z <= 0.0f) return false;
  const float a2 = alpha * alpha;
  const float cos2 = std::clamp((1.0f - std::pow(a2, 1.0f - u.x)) / (1.0f - a2), 0.0f, 1.0f);
  const float cos_t = std::sqrt(cos2), sin_t = std::sqrt(std::max(0.0f, 1.0f - cos2));
  const float phi = kTwoPi * u.y;
  const Vec3 h(sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t);
  if (dot(wo, h) <= 0.0f) return false;
  const Vec3 wi = reflect(wo, h);
  if (wi.z <= 0.0f) return false;
  const float wo_h = dot(wo, h);
  s.pdf = gtr1_d(h.z, alpha) * h.z / (4.0f * wo_h);
  s.wi = tilted ? coat.to_world(wi) : wi;
  s.flags = kFlags;
  if (!(s.pdf > 0.0f)) return false;
  const float value = shape(wo, wi);
  if (value > 0.0f) weight.add_to(f_cos, value);
  return true;
}

float ClearcoatLobe::sample_weight(Vec3 wo, ShadingContext& ctx) const {
  // The closure weight x Clearcoat (without the 0.25, which sits in the Fresnel term), so a
  // sharp coat reflecting the world gets its share of samples. Cycles 3.4 selects by the closure
  // weight alone (the mix weight, whatever the Clearcoat); either is unbiased, only noise differs.
  return weight.average() / kClearcoatWeightScale;
}

}  // namespace morpho
