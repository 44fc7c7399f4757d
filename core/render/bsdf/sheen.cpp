#include "render/bsdf/sheen.h"

#include "render/bsdf/cosine_sampling.h"

namespace morpho {

float SheenLobe::shape(Vec3 wo, Vec3 wi) const {
  if (wo.z < 0.0f || wi.z <= 0.0f) return 0.0f;
  const Vec3 h = normalize(wo + wi);
  return schlick_weight(dot(wi, h)) * wi.z;
}

void SheenLobe::eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const {
  const float s = shape(wo, wi);
  if (s > 0.0f) tint.add_to(f_cos, s);
}

float SheenLobe::pdf(Vec3 wo, Vec3 wi) const { return cosine_lobe_pdf(wo, wi, false); }

bool SheenLobe::sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const {
  return sample_cosine_lobe(*this, wo, u, ctx, s, f_cos);
}

}  // namespace morpho
