#include "render/render_mode.h"

#include "base/error.h"
#include "color/colorimetry.h"
#include "color/illuminant.h"

namespace morpho {

RenderMode render_mode_from_name(const std::string& name) {
  if (name == "hybrid") return RenderMode::Hybrid;
  if (name == "spectral") return RenderMode::Spectral;
  if (name == "rgb") return RenderMode::Rgb;
  if (name == "rgb_integrated") return RenderMode::RgbIntegrated;
  throw InputError("render mode must be 'hybrid', 'spectral', 'rgb' or 'rgb_integrated' (got '" + name + "')");
}

const char* render_mode_name(RenderMode mode) {
  switch (mode) {
    case RenderMode::Hybrid: return "hybrid";
    case RenderMode::Spectral: return "spectral";
    case RenderMode::Rgb: return "rgb";
    case RenderMode::RgbIntegrated: return "rgb_integrated";
  }
  return "hybrid";
}

IntegratorKind integrator_kind_from_name(const std::string& name) {
  if (name == "path") return IntegratorKind::Path;
  if (name == "whitted") return IntegratorKind::Whitted;
  throw InputError("integrator must be 'path' or 'whitted' (got '" + name + "')");
}

const char* integrator_kind_name(IntegratorKind kind) { return kind == IntegratorKind::Whitted ? "whitted" : "path"; }

Rgb rgb_from_emission(const DenseSpectrum& emission) { return linear_srgb_from_xyz(xyz_from_emission(emission)); }

Rgb rgb_from_reflectance_for_mode(const DenseSpectrum& reflectance, RenderMode mode) {
  if (mode == RenderMode::Rgb) {
    return {reflectance(kRgbShortcutWavelengthsNm[0]), reflectance(kRgbShortcutWavelengthsNm[1]),
            reflectance(kRgbShortcutWavelengthsNm[2])};
  }
  return linear_srgb_from_xyz(xyz_from_reflectance(reflectance, illuminant_spectrum("D65")));
}

namespace {

// Visits every tint of an element with whether it is an emission (illuminant-style) tint.
template <class F>
void for_each_tint(Element& element, F&& f) {
  std::visit(
      [&](auto& e) {
        using T = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<T, DiffuseElement>) f(e.albedo, false);
        else if constexpr (std::is_same_v<T, EmissionElement>) f(e.radiance, true);
        else if constexpr (std::is_same_v<T, TransparentElement>) return;  // stays RGB: a pass-through factor
        else f(e.tint, false);
      },
      element);
}

}  // namespace

Material material_for_mode(const Material& material, const RenderSettings& settings, std::vector<DenseSpectrum>& spectra) {
  Material out = material;
  const RenderMode mode = settings.mode;
  for (size_t index = 0; index < out.elements.size(); ++index) {
    Element& element = out.elements[index];
    const bool bound_color = out.has_bound_color(index);
    if (mode == RenderMode::Spectral) {
      for_each_tint(element, [&](Tint& tint, bool emission) {
        if (tint.spectral_domain()) return;
        if (bound_color) {
          // A colour from a texture is known per hit: upsampled there (bsdf_at.cpp). A node-driven
          // emission is upsampled per hit as an illuminant (Material::emission_per_hit).
          if (!emission) tint.per_hit = PerHitUpsampling::Reflectance;
          return;
        }
        const SpectrumKind kind = emission ? SpectrumKind::Illuminant : SpectrumKind::Reflectance;
        spectra.push_back(spectrum_from_linear_srgb(tint.rgb, settings.upsampling, kind));
        tint = Tint{Rgb(1.0f), int(spectra.size() - 1), tint.scale};
      });
    } else if (mode == RenderMode::Rgb || mode == RenderMode::RgbIntegrated) {
      for_each_tint(element, [&](Tint& tint, bool emission) {
        if (tint.per_hit == PerHitUpsampling::Reflectance) {
          // A linked From RGB colour: the Rgb mode's shortcut of its sigmoid per hit; integrated
          // under D65 it is the colour itself (the upsampling's round trip).
          tint.per_hit = mode == RenderMode::Rgb ? PerHitUpsampling::ThreeWavelengths : PerHitUpsampling::None;
          return;
        }
        if (!tint.spectral()) return;
        const DenseSpectrum& s = spectra.at(size_t(tint.spectrum));
        tint = Tint{emission ? rgb_from_emission(s) : rgb_from_reflectance_for_mode(s, mode), -1, tint.scale};
      });
      std::visit(
          [&](auto& e) {
            using T = std::decay_t<decltype(e)>;
            if constexpr (std::is_same_v<T, FilmElement>) {
              e.reduction = mode == RenderMode::Rgb ? SpectralReduction::ThreeWavelengths : SpectralReduction::CmfIntegrated;
            } else if constexpr (std::is_same_v<T, GlassElement>) {
              e.dispersion = -1;  // RGB: no dispersion
            }
          },
          element);
    }
  }
  out.finalize();
  return out;
}

}  // namespace morpho
