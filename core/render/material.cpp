#include "render/material.h"

#include <algorithm>
#include <atomic>

#include "optics/fresnel.h"
#include "shading/material_inputs.h"

namespace morpho {

float scalar_reflectance(float tint, FresnelModel fresnel, float ior, float cos_theta) {
  switch (fresnel) {
    case FresnelModel::None:
      return tint;
    case FresnelModel::Schlick:
      return fresnel_schlick(cos_theta, tint);
    case FresnelModel::Dielectric:
      return tint * fresnel_dielectric(cos_theta, ior);
    case FresnelModel::PrincipledV1: {
      const float fh = principled_fresnel_blend(ior, cos_theta);
      return tint * (1.0f - fh) + fh;
    }
  }
  return tint;
}

float principled_fresnel_blend(float ior, float cos_theta) {
  // ior = 2 / (1 - sqrt(0.08 specular)) - 1 >= 1, so F0 < 1.
  const float f0 = fresnel_dielectric(1.0f, ior);
  return (fresnel_dielectric(cos_theta, ior) - f0) / (1.0f - f0);
}

Rgb rgb_reflectance(const Tint& tint, FresnelModel fresnel, float ior, float cos_theta) {
  const Rgb& t = tint.rgb;
  if (fresnel == FresnelModel::Dielectric) return t * (tint.scale * fresnel_dielectric(cos_theta, ior));
  if (fresnel == FresnelModel::PrincipledV1) {
    const float fh = principled_fresnel_blend(ior, cos_theta);
    return (t * (1.0f - fh) + Rgb(fh)) * tint.scale;
  }
  return Rgb(scalar_reflectance(t.r, fresnel, ior, cos_theta), scalar_reflectance(t.g, fresnel, ior, cos_theta),
             scalar_reflectance(t.b, fresnel, ior, cos_theta)) *
         tint.scale;
}

bool is_spectral(const Element& element) {
  return std::visit(
      [](const auto& e) {
        using T = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<T, DiffuseElement>) return e.albedo.spectral_domain();
        else if constexpr (std::is_same_v<T, EmissionElement>) return e.radiance.spectral();
        else if constexpr (std::is_same_v<T, GlassElement>) return e.tint.spectral_domain() || e.dispersion >= 0;
        else if constexpr (std::is_same_v<T, FilmElement>) return e.reduction == SpectralReduction::None;
        else if constexpr (std::is_same_v<T, TransparentElement>) return false;  // RGB in every mode
        else return e.tint.spectral_domain();
      },
      element);
}

bool is_achromatic(const Element& element) {
  if (is_spectral(element)) return false;
  auto grey = [](const Tint& t) { return t.rgb.r == t.rgb.g && t.rgb.g == t.rgb.b; };
  return std::visit(
      [&](const auto& e) {
        using T = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<T, DiffuseElement>) return grey(e.albedo);
        else if constexpr (std::is_same_v<T, EmissionElement>) return grey(e.radiance);
        else if constexpr (std::is_same_v<T, FilmElement>) return false;  // reduced films are coloured
        else return grey(e.tint);  // Schlick, dielectric and no Fresnel keep a grey tint grey
      },
      element);
}

bool is_delta(const Element& element) {
  return std::visit(
      [](const auto& e) {
        using T = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<T, MirrorElement>) return true;
        else if constexpr (std::is_same_v<T, GlassElement>) return e.alpha < kMinGlossyAlpha && e.refraction_alpha < kMinGlossyAlpha;
        else if constexpr (std::is_same_v<T, FilmElement>) return e.alpha < kMinGlossyAlpha;
        else return false;
      },
      element);
}

void Material::finalize() {
  emission_rgb = Rgb();
  emission_spectral = Tint{Rgb(0.0f)};
  transparency = Rgb();
  has_delta = has_lobes = has_spectral = false;
  glossy_alpha = 0.0f;
  for (Element& element : elements) {
    // A glossy lobe smoother than GGX can represent is a mirror.
    if (auto* glossy = std::get_if<GlossyElement>(&element); glossy && glossy->alpha < kMinGlossyAlpha) {
      element = MirrorElement{glossy->tint, glossy->fresnel, glossy->ior};
    }
    if (auto* g = std::get_if<GlassElement>(&element); g && g->alpha < kMinGlossyAlpha) g->alpha = 0.0f;
    const bool emission = std::visit(
        [&](const auto& e) {
          using T = std::decay_t<decltype(e)>;
          if constexpr (std::is_same_v<T, EmissionElement>) {
            if (e.radiance.spectral()) emission_spectral = e.radiance;  // one spectral emission per material
            else emission_rgb += e.radiance.rgb * e.radiance.scale;
            return true;
          } else if constexpr (std::is_same_v<T, TransparentElement>) {
            transparency += e.tint.rgb * e.tint.scale;
            return true;
          } else {
            // The sharpest rough reflection lobe, for the Whitted integrator's world sampling.
            float alpha = 0.0f;
            if constexpr (std::is_same_v<T, GlossyElement>) alpha = e.alpha;
            if constexpr (std::is_same_v<T, FilmElement>) alpha = e.alpha >= kMinGlossyAlpha ? e.alpha : 0.0f;
            if (alpha > 0.0f) glossy_alpha = glossy_alpha > 0.0f ? std::min(glossy_alpha, alpha) : alpha;
            return false;
          }
        },
        element);
    if (emission) continue;
    has_spectral |= is_spectral(element);
    if (is_delta(element)) has_delta = true;
    else has_lobes = true;
  }
}

void Material::copy_derived_from(const Material& finalized) {
  // Every field finalize() sets, in its order (a field added there belongs here too).
  emission_rgb = finalized.emission_rgb;
  emission_spectral = finalized.emission_spectral;
  transparency = finalized.transparency;
  has_delta = finalized.has_delta;
  has_lobes = finalized.has_lobes;
  has_spectral = finalized.has_spectral;
  glossy_alpha = finalized.glossy_alpha;
}

bool Material::has_bound_color(size_t index) const {
  if (!program) return false;
  for (const InputBinding& b : program->bindings) {
    if (b.element == index && b.field == BoundField::Color) return true;
  }
  return false;
}

uint64_t new_shading_stamp() {
  static std::atomic<uint64_t> last{0};
  return last.fetch_add(1, std::memory_order_relaxed) + 1;
}

Material default_material() {
  Material m;
  m.name = "Default";
  m.elements.push_back(DiffuseElement{Tint{Rgb(0.8f)}});
  m.finalize();
  return m;
}

}  // namespace morpho
