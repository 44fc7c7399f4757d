#include "render/bsdf/bsdf_at.h"

#include "render/scene.h"

namespace morpho {
namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

LobeTint lobe_tint(const Tint& tint, ShadingContext& ctx) {
  LobeTint out;
  out.scale = tint.scale;
  if (tint.spectral() && ctx.spectral_active()) {
    out.domain = LobeDomain::Spectral;
    out.values = ctx.spectrum_values(tint.spectrum);
    out.n = ctx.n();
    return out;
  }
  out.rgb = tint.rgb;
  out.domain = tint.rgb.r == tint.rgb.g && tint.rgb.g == tint.rgb.b ? LobeDomain::Grey : LobeDomain::Rgb;
  return out;
}

Bsdf bsdf_at(const Material& material, const SurfacePoint& sp, ShadingContext& ctx) {
  Bsdf bsdf(sp.ns, sp.ng);
  for (const Element& element : material.elements) {
    std::visit(Overloaded{
                   [&](const DiffuseElement& e) {
                     if (e.model == DiffuseModel::PrincipledBurley) {
                       bsdf.add(PrincipledDiffuseLobe{lobe_tint(e.albedo, ctx), e.roughness});
                     } else {
                       bsdf.add(LambertLobe{lobe_tint(e.albedo, ctx)});
                     }
                   },
                   [&](const SheenElement& e) { bsdf.add(SheenLobe{lobe_tint(e.tint, ctx)}); },
                   [&](const TranslucentElement& e) { bsdf.add(TranslucentLobe{lobe_tint(e.tint, ctx)}); },
                   [&](const ClearcoatElement& e) {
                     bsdf.add(ClearcoatLobe{lobe_tint(e.tint, ctx), std::clamp(e.alpha, 1e-4f, 0.999f)});
                   },
                   [&](const GlossyElement& e) {
                     bsdf.add(GlossyLobe{FresnelTint{lobe_tint(e.tint, ctx), e.fresnel, e.ior}, e.alpha});
                   },
                   [&](const MirrorElement& e) { bsdf.add(MirrorLobe{FresnelTint{lobe_tint(e.tint, ctx), e.fresnel, e.ior}}); },
                   [&](const GlassElement& e) {
                     const SpectralScene* spectral = ctx.spectral_scene();
                     const bool dispersive = e.dispersion >= 0 && ctx.spectral_active() && spectral &&
                                             spectral->basis().representation() != SpectralRepresentation::Composite;
                     if (dispersive) {
                       const RefractiveIndex& index = spectral->scene().dispersions()[size_t(e.dispersion)];
                       bsdf.add(DispersiveDielectricLobe{lobe_tint(e.tint, ctx), &index, sp.front});
                     } else if (e.refraction_alpha >= kMinGlossyAlpha || (e.refraction_alpha >= 0.0f && e.alpha >= kMinGlossyAlpha)) {
                       // Principled transmission with its own refraction roughness (Cycles 3.4).
                       bsdf.add(PrincipledGlassLobe{lobe_tint(e.tint, ctx), sp.front ? e.ior : 1.0f / e.ior,
                                                    std::max(e.alpha, kMinGlossyAlpha), std::max(e.refraction_alpha, kMinGlossyAlpha)});
                     } else {
                       bsdf.add(DielectricLobe{lobe_tint(e.tint, ctx), sp.front ? e.ior : 1.0f / e.ior, e.alpha});
                     }
                   },
                   [&](const EmissionElement&) {},
                   [&](const TransparentElement&) {},  // passed through by the integrators, not a lobe
                   [&](const FilmElement& e) {
                     LobeTint tint = lobe_tint(e.tint, ctx);
                     if (e.reduction == SpectralReduction::None && tint.domain == LobeDomain::Rgb) tint.domain = LobeDomain::Grey;
                     bsdf.add(ThinFilmLobe{e.film, e.reduction, tint, e.alpha, e.thickness_scale});
                   },
               },
               element);
  }
  bsdf.prepare(sp.wo, ctx);
  return bsdf;
}

}  // namespace morpho
