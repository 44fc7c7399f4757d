#include "render/bsdf/lambert.h"

#include "render/sampling.h"

namespace morpho {

void LambertLobe::eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return;
  albedo.add_to(f_cos, wi.z * kInvPi);
}

float LambertLobe::pdf(Vec3 wo, Vec3 wi) const { return wo.z > 0.0f && wi.z > 0.0f ? wi.z * kInvPi : 0.0f; }

bool LambertLobe::sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const {
  if (wo.z <= 0.0f) return false;
  s.wi = sample_cosine_hemisphere(u);
  s.pdf = s.wi.z * kInvPi;
  s.flags = kFlags;
  if (!(s.pdf > 0.0f)) return false;
  eval(wo, s.wi, ctx, f_cos);
  return true;
}

}  // namespace morpho
