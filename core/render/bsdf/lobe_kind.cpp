#include "render/bsdf/lobe_kind.h"

#include <type_traits>

#include "optics/fresnel.h"

namespace morpho {
namespace {

BsdfValue& of(BsdfValue (&colors)[kLobeKindCount], LobeKind kind) { return colors[int(kind)]; }

}  // namespace

void add_lobe_colors(const Lobe& lobe, Vec3 wo, ShadingContext& ctx, BsdfValue (&colors)[kLobeKindCount],
                     bool films_as_white_rgb) {
  const float cos_o = std::max(wo.z, 0.0f);
  std::visit(
      [&](const auto& l) {
        using L = std::decay_t<decltype(l)>;
        if constexpr (std::is_same_v<L, LambertLobe> || std::is_same_v<L, PrincipledDiffuseLobe>) {
          l.albedo.add_to(of(colors, LobeKind::Diffuse), 1.0f);
        } else if constexpr (std::is_same_v<L, SheenLobe> || std::is_same_v<L, TranslucentLobe>) {
          l.tint.add_to(of(colors, LobeKind::Diffuse), 1.0f);  // Cycles: the closure weight
        } else if constexpr (std::is_same_v<L, GlossyLobe> || std::is_same_v<L, MirrorLobe> ||
                             std::is_same_v<L, AnisotropicGlossyLobe>) {
          if (l.color.fresnel == FresnelModel::PrincipledV1) {
            // The Principled specular: Cycles 3.4 files its closure weight, weight x (1 - final
            // transmission) (svm_closure.h's bsdf_alloc(spec_weight)), grey; cspec0 and the
            // Fresnel blend sit in its evaluation. Measured in Blender 3.4: GlossCol 1.0 for
            // Specular 0.5 on a coloured base.
            of(colors, LobeKind::Glossy).add_grey(l.color.tint.scale);
          } else {
            l.color.add_to(of(colors, LobeKind::Glossy), cos_o, 1.0f);
          }
        } else if constexpr (std::is_same_v<L, ClearcoatLobe>) {
          // Cycles 3.4's Glossy Color is the closure's weight, the Principled node's mix weight,
          // whatever the Clearcoat above the cutoff (svm_closure.h's bsdf_alloc(weight)): the
          // 0.25 * Clearcoat and the Fresnel at the coat's own normal sit in its evaluation
          // (extra->fresnel_color), so the colour depends on no cosine. Measured in Blender 3.4:
          // GlossCol 1.0 everywhere for Clearcoat 0.2, 0.5 and 1, with or without a Clearcoat Normal.
          if (l.coat > kClearcoatWeightScale * kClearcoatCutoff) l.weight.add_to(of(colors, LobeKind::Glossy), 1.0f / l.coat);
        } else if constexpr (std::is_same_v<L, PrincipledGlassLobe>) {
          const float fr = fresnel_dielectric(cos_o, l.eta);
          of(colors, LobeKind::Glossy).add_grey(fr * l.transmission.scale);
          l.transmission.add_to(of(colors, LobeKind::Transmission), 1.0f - fr);
        } else if constexpr (std::is_same_v<L, DielectricLobe>) {
          const float fr = fresnel_dielectric(cos_o, l.eta);
          of(colors, LobeKind::Glossy).add_grey(fr * l.transmission.scale);
          l.transmission.add_to(of(colors, LobeKind::Transmission), 1.0f - fr);
        } else if constexpr (std::is_same_v<L, DispersiveDielectricLobe>) {
          const int n = ctx.n();
          if (n == 0) return;
          float eta[kMaxSpectralSamples], reflectance[kMaxSpectralSamples], transmitted[kMaxSpectralSamples];
          l.fresnel(wo, ctx, eta, reflectance);
          const LobeTint& t = l.transmission;
          for (int i = 0; i < n; ++i) {
            const float tint = t.domain == LobeDomain::Spectral && t.values ? t.values[i] : t.rgb.g;
            transmitted[i] = (1.0f - reflectance[i]) * tint;
          }
          of(colors, LobeKind::Glossy).add_spectral(reflectance, t.scale, n);
          of(colors, LobeKind::Transmission).add_spectral(transmitted, t.scale, n);
        } else {
          static_assert(std::is_same_v<L, ThinFilmLobe>, "every lobe has its pass colour");
          // A grey-tinted film in spectral work: its colour's RGB from the film's table
          // (ThinFilmLobe::add_reflectance's grey factor, the values' response to white).
          const bool grey_tint = !(l.tint.domain == LobeDomain::Spectral && l.tint.values);
          if (films_as_white_rgb && grey_tint && l.reduction == SpectralReduction::None) {
            if (const FilmWhiteResponseTable* table = ctx.film_white_response(l.film, l.thickness_scale)) {
              of(colors, LobeKind::Glossy).add_rgb(table->at(cos_o) * (l.tint.rgb.g * l.tint.scale));
              return;
            }
          }
          l.add_reflectance(cos_o, 1.0f, ctx, of(colors, LobeKind::Glossy));
        }
      },
      lobe);
}

}  // namespace morpho
