#include "render/integrators/primary_lobes.h"

#include <type_traits>
#include <variant>

namespace morpho {
namespace {

// Whether a lobe's colour (add_lobe_colors) reads no view angle and no film table.
bool color_ignores_view(const Lobe& lobe) {
  return std::visit(
      [](const auto& l) {
        using L = std::decay_t<decltype(l)>;
        if constexpr (std::is_same_v<L, LambertLobe> || std::is_same_v<L, PrincipledDiffuseLobe> || std::is_same_v<L, SheenLobe> ||
                      std::is_same_v<L, TranslucentLobe> || std::is_same_v<L, ClearcoatLobe>) {
          return true;
        } else if constexpr (std::is_same_v<L, GlossyLobe> || std::is_same_v<L, MirrorLobe> ||
                             std::is_same_v<L, AnisotropicGlossyLobe>) {
          return l.color.fresnel == FresnelModel::None || l.color.fresnel == FresnelModel::PrincipledV1;
        } else {
          return false;
        }
      },
      lobe);
}

}  // namespace

uint8_t lobe_kinds_of(const Bsdf& bsdf) {
  uint8_t kinds = 0;
  for (int i = 0; i < bsdf.lobe_count(); ++i) kinds |= std::visit([](const auto& l) { return lobe_kinds(l.flags()); }, bsdf.lobe(i));
  return kinds;
}

void primary_colors(const Bsdf& bsdf, Vec3 wo, ShadingContext& ctx, SpectralSample& spectral, uint32_t kinds,
                    Rgb (&out)[kLobeKindCount]) {
  BsdfValue colors[kLobeKindCount];
  const Vec3 wo_local = bsdf.frame().to_local(wo);
  // A film's colour comes as the RGB of its response to white from its table against cos
  // (render/film_white_response.h: the same value as below to float rounding).
  for (int i = 0; i < bsdf.lobe_count(); ++i) add_lobe_colors(bsdf.lobe(i), wo_local, ctx, colors, true);
  for (; kinds; kinds &= kinds - 1) {
    const int k = __builtin_ctz(kinds);
    const BsdfValue& c = colors[k];
    Rgb rgb = c.rgb + Rgb(c.grey);
    if (c.has_spectral) {
      // A spectral lobe's colour: the RGB of its response to white light (as the path's
      // throughput estimate takes it).
      SampledSpectrum lobe, response;
      spectral.coefficients_from_values(c.spectral, lobe);
      spectral.basis().add_product(response, spectral.smooth_white(), lobe, 1.0f);
      rgb += spectral.rgb_from_spectral(response);
    }
    out[k] = rgb;
  }
}

PrimaryLobes primary_kinds(const Bsdf& bsdf) {
  PrimaryLobes p;
  p.kinds = lobe_kinds_of(bsdf);
  p.single_kind = p.kinds && !(p.kinds & (p.kinds - 1)) ? int8_t(__builtin_ctz(p.kinds)) : int8_t(-1);
  return p;
}

PrimaryLobes primary_lobes(const Bsdf& lobes, ShadingContext& ctx, SpectralSample& spectral) {
  PrimaryLobes p = primary_kinds(lobes);
  bool fixed = true;
  for (int i = 0; i < lobes.lobe_count(); ++i) fixed = fixed && color_ignores_view(lobes.lobe(i));
  // Hero draws the wavelengths a spectral colour is converted at per sample.
  if (!fixed || (lobes.has_spectral() && spectral.draws_wavelengths())) return p;
  primary_colors(lobes, lobes.frame().to_world(Vec3(0.0f, 0.0f, 1.0f)), ctx, spectral, (1u << kLobeKindCount) - 1u, p.colors);
  p.fixed_colors = true;
  return p;
}

}  // namespace morpho
