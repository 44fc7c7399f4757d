#include "render/bsdf/glossy.h"

#include "render/bsdf/microfacet.h"

namespace morpho {

void GlossyLobe::eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const {
  float cos_h;
  const float shape = ggx_reflection_shape(wo, wi, alpha, cos_h);
  if (!(shape > 0.0f)) return;
  color.add_to(f_cos, cos_h, shape);
}

float GlossyLobe::pdf(Vec3 wo, Vec3 wi) const { return ggx_visible_reflection_pdf(wo, wi, alpha); }

bool GlossyLobe::sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const {
  if (wo.z <= 0.0f) return false;
  const Vec3 h = ggx_sample_visible_normal(wo, u, alpha);
  s.wi = reflect(wo, h);
  if (s.wi.z <= 0.0f) return false;  // reflected below the surface: no sample (energy lost, as in Cycles)
  s.pdf = ggx_visible_reflection_pdf(wo, s.wi, alpha);
  s.flags = kFlags;
  if (!(s.pdf > 0.0f)) return false;
  eval(wo, s.wi, ctx, f_cos);
  return true;
}

}  // namespace morpho
