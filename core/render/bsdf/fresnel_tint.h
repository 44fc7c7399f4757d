// A lobe colour with its Fresnel term (Blender's Glossy BSDF: none; Principled metallic: Schlick
// with the tint as F0; Principled specular: the exact dielectric Fresnel times the tint), in the
// tint's domain: RGB per channel, grey, or per evaluation wavelength.
#pragma once

#include <algorithm>

#include "render/bsdf/lobe.h"
#include "render/material.h"
#include "optics/fresnel.h"

namespace morpho {

struct FresnelTint {
  LobeTint tint;
  FresnelModel fresnel = FresnelModel::None;
  float ior = 1.5f;

  // out += shape * scale * Fresnel(tint, cos_theta) in the tint's domain.
  void add_to(BsdfValue& out, float cos_theta, float shape) const {
    switch (tint.domain) {
      case LobeDomain::Rgb:
        out.add_rgb(rgb_reflectance(Tint{tint.rgb, -1, tint.scale}, fresnel, ior, cos_theta) * shape);
        break;
      case LobeDomain::Grey:
        out.add_grey(rgb_reflectance(Tint{tint.rgb, -1, tint.scale}, fresnel, ior, cos_theta).g * shape);
        break;
      case LobeDomain::Spectral: {
        float values[kMaxSpectralSamples];
        for (int i = 0; i < tint.n; ++i) values[i] = scalar_reflectance(tint.values ? tint.values[i] : 1.0f, fresnel, ior, cos_theta);
        out.add_spectral(values, shape * tint.scale, tint.n);
        break;
      }
    }
  }
  // The mean reflectance at cos_theta, for choosing between lobes.
  float average(float cos_theta) const {
    const float t = tint.average();
    switch (fresnel) {
      case FresnelModel::None: return t;
      case FresnelModel::Schlick: return tint.scale > 0.0f ? tint.scale * fresnel_schlick(cos_theta, t / tint.scale) : 0.0f;
      case FresnelModel::Dielectric: return t * fresnel_dielectric(cos_theta, ior);
      case FresnelModel::PrincipledV1: {
        // Affine in cspec0: the mean over channels is F of the mean tint.
        const float fh = principled_fresnel_blend(ior, cos_theta);
        return t * (1.0f - fh) + tint.scale * fh;
      }
    }
    return t;
  }
};

// The reflection of the Principled BSDF's glass (Cycles 3.4 svm_closure.h: its reflection closure
// has cspec0 = lerp(1, base colour, Specular Tint) and Fresnel-interpolates it per microfacet,
// interpolate_fresnel_color: cspec0 (1 - FH) + FH, FH the dielectric Fresnel at wi.h rescaled to
// [0, 1]). out += weight * that, in the tint's domain; without Specular Tint it is white (grey).
inline void add_principled_glass_reflection(BsdfValue& out, const LobeTint& tint, float specular_tint, float eta,
                                            float cos_h, float weight) {
  if (specular_tint <= 0.0f) {
    out.add_grey(weight);
    return;
  }
  const float fh = principled_fresnel_blend(eta, std::clamp(cos_h, 0.0f, 1.0f));
  const auto tinted = [&](float t) { return (1.0f - specular_tint + specular_tint * t) * (1.0f - fh) + fh; };
  switch (tint.domain) {
    case LobeDomain::Grey: out.add_grey(weight * tinted(tint.rgb.g)); break;
    case LobeDomain::Rgb: out.add_rgb(Rgb(tinted(tint.rgb.r), tinted(tint.rgb.g), tinted(tint.rgb.b)) * weight); break;
    case LobeDomain::Spectral: {
      float values[kMaxSpectralSamples];
      for (int i = 0; i < tint.n; ++i) values[i] = tinted(tint.values ? tint.values[i] : 1.0f);
      out.add_spectral(values, weight, tint.n);
      break;
    }
  }
}

}  // namespace morpho
