#include "render/bsdf/principled_diffuse.h"

#include "render/bsdf/cosine_sampling.h"

namespace morpho {

float PrincipledDiffuseLobe::shape(Vec3 wo, Vec3 wi) const {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  const float fl = schlick_weight(wi.z), fv = schlick_weight(wo.z);
  const float lambert = (1.0f - 0.5f * fv) * (1.0f - 0.5f * fl);
  // LH2 = 2 (wi.h)^2 = 1 + wi.wo (h the bisector of wi and wo), as Cycles computes it.
  const float rr = roughness * (dot(wi, wo) + 1.0f);
  const float retro = rr * (fl + fv + fl * fv * (rr - 1.0f));
  return kInvPi * wi.z * (lambert + retro);
}

void PrincipledDiffuseLobe::eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const {
  const float s = shape(wo, wi);
  if (s > 0.0f) albedo.add_to(f_cos, s);
}

float PrincipledDiffuseLobe::pdf(Vec3 wo, Vec3 wi) const { return cosine_lobe_pdf(wo, wi, false); }

bool PrincipledDiffuseLobe::sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s,
                                   BsdfValue& f_cos) const {
  return sample_cosine_lobe(*this, wo, u, ctx, s, f_cos);
}

}  // namespace morpho
