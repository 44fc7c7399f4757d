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

// A coat normal (world space) in the shading frame; one (nearly) equal to the shading normal, or
// facing away from it, leaves the coat untilted.
void tilt_clearcoat(ClearcoatLobe& coat, const Frame& frame, Vec3 normal) {
  const Vec3 n = frame.to_local(normal);
  if (!(n.z > 0.0f) || n.z >= 1.0f - 1e-7f) return;
  coat.tilted = true;
  coat.normal = normalize(n);
}

// Rodrigues' rotation of v about the unit axis k by `angle` (Cycles' rotate_around_axis).
Vec3 rotate_around_axis(Vec3 v, Vec3 k, float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  return v * c + cross(k, v) * s + k * (dot(k, v) * (1.0f - c));
}

// The Principled specular's anisotropic lobe (Cycles 3.4 svm_closure.h): the tangent rotated
// about the shading normal by rotation x 2 pi, projected on the shading plane
// (make_orthonormals_tangent). False when the tangent lies along the normal (no direction).
bool anisotropic_lobe(const GlossyElement& e, const Frame& frame, AnisotropicGlossyLobe& lobe) {
  const Vec3 t = e.rotation != 0.0f ? rotate_around_axis(e.tangent, frame.n, e.rotation * kTwoPi) : e.tangent;
  const Vec3 local = frame.to_local(t);
  const float len = std::sqrt(local.x * local.x + local.y * local.y);
  if (!(len > 1e-6f) || !std::isfinite(len)) return false;
  lobe.tangent_cos = local.x / len;
  lobe.tangent_sin = local.y / len;
  principled_anisotropic_alphas(e.alpha, e.anisotropy, lobe.alpha_x, lobe.alpha_y);
  return true;
}

// A colour whose lobe_tint is the same in every camera sample and at every hit.
bool constant_tint(const Tint& tint) { return !tint.spectral() && tint.per_hit == PerHitUpsampling::None; }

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
  const bool grey = tint.rgb.r == tint.rgb.g && tint.rgb.g == tint.rgb.b;
  if (tint.per_hit == PerHitUpsampling::Reflectance && ctx.spectral_active() && !grey) {
    // A texture's colour at a spectral element: upsampled here, at this hit (a grey one is the
    // constant spectrum: exact as a grey factor, and it keeps both parts unconverted).
    out.domain = LobeDomain::Spectral;
    out.values = ctx.upsampled_values(tint.rgb);
    out.n = ctx.n();
    return out;
  }
  if (tint.per_hit == PerHitUpsampling::ThreeWavelengths && !grey) out.rgb = ctx.upsampled_rgb_shortcut(tint.rgb);
  out.domain = out.rgb.r == out.rgb.g && out.rgb.g == out.rgb.b ? LobeDomain::Grey : LobeDomain::Rgb;
  return out;
}

Bsdf bsdf_at(const Material& material, const SurfacePoint& sp, ShadingContext& ctx) {
  Bsdf bsdf(sp.ns, sp.ng);
  if (sp.bumped) bsdf.set_smooth_normal(sp.ns_smooth);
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
                     Tint reflected = e.tint;
                     reflected.scale *= e.coat;
                     ClearcoatLobe coat{lobe_tint(reflected, ctx), std::clamp(e.alpha, 1e-4f, 0.999f), e.coat};
                     if (e.has_normal) tilt_clearcoat(coat, bsdf.frame(), e.normal);
                     bsdf.add(coat);
                   },
                   [&](const GlossyElement& e) {
                     const FresnelTint color{lobe_tint(e.tint, ctx), e.fresnel, e.ior};
                     AnisotropicGlossyLobe aniso{color};
                     if (e.anisotropy > 0.0f && e.has_tangent && anisotropic_lobe(e, bsdf.frame(), aniso)) {
                       bsdf.add(aniso);
                     } else {
                       bsdf.add(GlossyLobe{color, e.alpha});
                     }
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
                                                    std::max(e.alpha, kMinGlossyAlpha), std::max(e.refraction_alpha, kMinGlossyAlpha),
                                                    e.specular_tint});
                     } else {
                       bsdf.add(DielectricLobe{lobe_tint(e.tint, ctx), sp.front ? e.ior : 1.0f / e.ior, e.alpha, e.specular_tint});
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

bool has_constant_lobes(const Material& material) {
  if (material.program) return false;
  for (const Element& element : material.elements) {
    const bool constant = std::visit(Overloaded{
                                         [](const DiffuseElement& e) { return constant_tint(e.albedo); },
                                         [](const SheenElement& e) { return constant_tint(e.tint); },
                                         [](const TranslucentElement& e) { return constant_tint(e.tint); },
                                         [](const ClearcoatElement& e) { return constant_tint(e.tint) && !e.has_normal; },
                                         [](const GlossyElement& e) {
                                           return constant_tint(e.tint) && !(e.anisotropy > 0.0f && e.has_tangent);
                                         },
                                         [](const MirrorElement& e) { return constant_tint(e.tint); },
                                         [](const GlassElement&) { return false; },
                                         [](const EmissionElement&) { return true; },
                                         [](const TransparentElement&) { return true; },
                                         [](const FilmElement& e) { return constant_tint(e.tint); },
                                     },
                                     element);
    if (!constant) return false;
  }
  return true;
}

Bsdf constant_lobes(const Material& material, ShadingContext& ctx) {
  SurfacePoint neutral;
  neutral.ns = neutral.ng = neutral.wo = Vec3(0.0f, 0.0f, 1.0f);
  neutral.bumped = false;
  return bsdf_at(material, neutral, ctx);
}

Bsdf bsdf_from_constant_lobes(const Bsdf& lobes, const SurfacePoint& sp, ShadingContext& ctx) {
  // bsdf_at's steps around its element loop, in its order.
  Bsdf bsdf(sp.ns, sp.ng, lobes);
  if (sp.bumped) bsdf.set_smooth_normal(sp.ns_smooth);
  bsdf.prepare(sp.wo, ctx);
  return bsdf;
}

}  // namespace morpho
