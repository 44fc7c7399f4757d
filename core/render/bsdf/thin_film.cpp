#include "render/bsdf/thin_film.h"

#include "render/bsdf/microfacet.h"

namespace morpho {

void ThinFilmLobe::add_reflectance(float c, float shape, ShadingContext& ctx, BsdfValue& out) const {
  if (reduction != SpectralReduction::None) {
    out.add_rgb(ctx.reduced_film(film, reduction, c, thickness_scale) * tint.rgb * (shape * tint.scale));
    return;
  }
  const int n = ctx.n();
  float values[kMaxSpectralSamples];
  ctx.film_values(film, c, values, thickness_scale);
  if (tint.domain == LobeDomain::Spectral && tint.values) {
    for (int i = 0; i < n; ++i) values[i] *= tint.values[i];
    out.add_spectral(values, shape * tint.scale, n);
  } else {
    out.add_spectral(values, shape * tint.rgb.g * tint.scale, n);  // a grey factor on the film
  }
}

void ThinFilmLobe::eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const {
  if (mirror()) return;
  float cos_h;
  const float shape = ggx_reflection_shape(wo, wi, alpha, cos_h);
  if (!(shape > 0.0f)) return;
  add_reflectance(cos_h, shape, ctx, f_cos);
}

float ThinFilmLobe::pdf(Vec3 wo, Vec3 wi) const { return mirror() ? 0.0f : ggx_visible_reflection_pdf(wo, wi, alpha); }

bool ThinFilmLobe::sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const {
  if (wo.z <= 0.0f) return false;
  if (mirror()) {
    s.wi = Vec3(-wo.x, -wo.y, wo.z);
    s.pdf = 1.0f;
    s.flags = flags();
    add_reflectance(wo.z, 1.0f, ctx, f_cos);
    return true;
  }
  const Vec3 h = ggx_sample_visible_normal(wo, u, alpha);
  s.wi = reflect(wo, h);
  if (s.wi.z <= 0.0f) return false;
  s.pdf = ggx_visible_reflection_pdf(wo, s.wi, alpha);
  s.flags = flags();
  if (!(s.pdf > 0.0f)) return false;
  eval(wo, s.wi, ctx, f_cos);
  return true;
}

}  // namespace morpho
