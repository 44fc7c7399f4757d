// Reflection from a multilayer thin film (Hirayama et al.) or a bare conductor (a film with no
// layers on an n,k substrate): the film's reflectance R(lambda, cos) is the Fresnel term of a
// mirror (alpha = 0, R at cos_o) or of a GGX lobe (R at the half vector, Walter et al. 2007).
// Spectral in the hybrid and spectral modes (R at every evaluation wavelength, times a grey or
// spectral tint); in the RGB modes the film is reduced to RGB at each shading point
// (render_mode.h) and the lobe is an RGB lobe.
#pragma once

#include "render/bsdf/lobe.h"
#include "render/bsdf/shading_context.h"

namespace morpho {

struct ThinFilmLobe {
  int film = 0;
  SpectralReduction reduction = SpectralReduction::None;
  LobeTint tint;        // grey or spectral (None); RGB (reduced)
  float alpha = 0.0f;   // 0: mirror
  float thickness_scale = 1.0f;  // multiplies the film table's layer thicknesses (per hit)

  bool mirror() const { return alpha < kMinGlossyAlpha; }
  uint8_t flags() const { return kLobeReflection | (mirror() ? kLobeSpecular : kLobeGlossy); }
  LobeDomain domain() const { return reduction == SpectralReduction::None ? LobeDomain::Spectral : LobeDomain::Rgb; }
  void eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  bool sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const;
  float sample_weight(Vec3 wo, ShadingContext& ctx) const { return ctx.film_albedo(film) * tint.average(); }

  // out += shape * tint * R(cos) in the lobe's domain (R from the film's cosine table where it
  // has one, ShadingContext::film_values).
  void add_reflectance(float cos_theta, float shape, ShadingContext& ctx, BsdfValue& out) const;
};

}  // namespace morpho
