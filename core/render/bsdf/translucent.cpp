#include "render/bsdf/translucent.h"

#include "render/bsdf/cosine_sampling.h"

namespace morpho {

void TranslucentLobe::eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const {
  if (wo.z <= 0.0f || wi.z >= 0.0f) return;
  tint.add_to(f_cos, -wi.z * kInvPi);
}

float TranslucentLobe::pdf(Vec3 wo, Vec3 wi) const { return cosine_lobe_pdf(wo, wi, true); }

bool TranslucentLobe::sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const {
  return sample_cosine_lobe(*this, wo, u, ctx, s, f_cos);
}

}  // namespace morpho
