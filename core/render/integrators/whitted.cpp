#include "render/integrators/whitted.h"

#include <cmath>
#include <limits>

#include "base/limits.h"
#include "render/bsdf/bsdf_at.h"
#include "render/bsdf/microfacet.h"
#include "render/integrators/transparency.h"
#include "shading/hit_context.h"

namespace morpho {
namespace {

constexpr float kShadowEpsilon = 1e-4f;  // shadow rays stop this fraction short of the light
constexpr float kInfinity = std::numeric_limits<float>::infinity();

}  // namespace

struct WhittedIntegrator::Context {
  const SampleStream& samples;
  SpectralSample& spectral;
  RayCounters& counters;
  ShadingContext shading;
  float time;  // the camera ray's time within the shutter: every ray of the sample is traced at it
  int transparent_crossings = 0;  // passes through transparent surfaces on the current ray tree branch
  uint32_t rays = 0;  // secondary rays of this camera sample (limits::kMaxRaysPerCameraSample)
  // RGB of a radiance; safe without spectral work (then there is no spectral part).
  Rgb spectral_rgb_total(const Radiance& r) const { return r.has_spectral() ? spectral.rgb_total(r) : r.rgb; }
};

WhittedIntegrator::WhittedIntegrator(const Scene& scene, const RenderSettings& settings, const SpectralScene* spectral)
    : scene_(scene),
      settings_(settings),
      spectral_scene_(spectral),
      world_rgb_(scene.world_radiance()),
      world_program_(scene.world_program()),
      transparent_scene_(scene_has_transparency(scene)) {
  const bool basis = spectral && spectral->has_basis();
  world_spectral_ = basis && (settings.mode == RenderMode::Spectral || scene.world_spectrum() != nullptr);
}

Radiance WhittedIntegrator::shade_primary(const Ray& ray, const Hit& hit, const SampleStream& samples,
                                          SpectralSample& spectral, RayCounters& counters, float& coverage) const {
  Context ctx{samples, spectral, counters, ShadingContext(spectral, spectral_scene_), ray.time};
  coverage = hit.valid() ? 1.0f : 0.0f;
  if (!hit.valid()) return miss(ray, 0, ctx);
  return shade(ray, hit, 0, ctx);
}

Radiance WhittedIntegrator::trace(const Ray& ray, int depth, Context& ctx, bool spectral_caller) const {
  // A ray budget per camera sample: glass inside glass doubles the rays at every bounce.
  if (++ctx.rays > limits::kMaxRaysPerCameraSample) {
    ++ctx.counters.truncated;
    return {};
  }
  Hit hit;
  ++ctx.counters.secondary;
  if (!scene_.embree().intersect(ray, hit)) return miss(ray, depth, ctx, spectral_caller);
  return shade(ray, hit, depth, ctx);
}

Rgb WhittedIntegrator::world_rgb(const Ray& ray, bool camera_ray) const {
  return world_program_ ? world_rgb_towards(scene_, ray.origin, ray.direction, camera_ray) : world_rgb_;
}

Radiance WhittedIntegrator::miss(const Ray& ray, int depth, Context& ctx, bool spectral_caller) const {
  Radiance r;
  if (depth == 0 && settings_.transparent) return r;  // Film > Transparent hides the world
  // The world is a light and carries both forms (Dong et al. 2006, Sec. 3): a spectral element
  // reflecting it takes its spectrum. Converting the RGB form at the element instead would give
  // the linear primaries' metamer r B_r + g B_g + b B_b, not the spectrum the world's direct
  // light (and spectral mode) uses: on a strongly varying film that is a visible colour shift.
  if (world_spectral_ || (spectral_caller && ctx.spectral.active())) r.spectral = ctx.spectral.world();
  else r.rgb = world_rgb(ray, depth == 0);
  return r;
}

Radiance WhittedIntegrator::shade(const Ray& ray, const Hit& hit, int depth, Context& ctx) const {
  SurfacePoint sp;
  if (!surface_point_from_hit(scene_, ray, hit, sp)) return {};
  // Node inputs at this hit (each depth keeps its per-hit material while deeper hits are shaded).
  apply_material_inputs(scene_, ray, depth == 0, sp, shading_scratch(depth));
  const Material& m = *sp.material;
  ++ctx.counters.shading;
  const bool spectral_work = ctx.spectral.active() && (m.has_spectral || m.emission_spectral.spectral());
  if (spectral_work) ++ctx.counters.spectral_shading;

  Radiance L;
  L.rgb = m.emission_rgb;
  if (m.emission_spectral.spectral() && ctx.spectral.active()) {
    L.add_spectral(ctx.spectral.emission(m.emission_spectral.spectrum), m.emission_spectral.scale);
  }
  const Rgb transparency = m.transparency;  // read now: the pass below reuses this depth's scratch
  if (m.has_lobes || m.has_delta) {
    const Bsdf bsdf = bsdf_at(m, sp, ctx.shading);
    if (bsdf.has_non_delta()) direct_light(sp, bsdf, depth, ctx, L);
    if (bsdf.has_delta() && depth < settings_.max_depth) specular(sp, bsdf, depth, ctx, L);
  }
  if (!transparency.is_black() && ctx.transparent_crossings <= settings_.light_paths.transparent_max_bounces) {
    // Straight through (Transparent BSDF, Principled Alpha): the light behind times the
    // transparency, at the same depth (a transparent pass is not a bounce); cap N allows N + 1
    // passes, as the path tracer reaches the surface behind the (N+1)-th (for its emission). Grey transparency
    // scales both parts; a coloured one filters the RGB part (and the spectral part by luminance).
    const Vec3 d = normalize(ray.direction);
    ++ctx.transparent_crossings;
    const Radiance behind = trace({sp.offset_origin(d), d, 0.0f, 1e30f, ctx.time}, depth, ctx, false);
    --ctx.transparent_crossings;
    if (transparency.r == transparency.g && transparency.g == transparency.b) {
      L.add_scaled(behind, transparency.g);
    } else {
      L.rgb += behind.rgb * transparency;
      if (behind.has_spectral()) L.add_spectral(behind.spectral, transparency.luminance());
    }
  }
  return L;
}

void WhittedIntegrator::direct_light(const SurfacePoint& sp, const Bsdf& bsdf, int depth, Context& ctx, Radiance& L) const {
  const auto& lights = scene_.lights();
  const uint32_t num_lights = uint32_t(lights.size());
  SampledSpectrum f_coeffs;
  auto gather = [&](Vec3 wi, float t_max, const Rgb& light_rgb, auto&& light_spectral, float weight) {
    BsdfValue f;
    float pdf;
    bsdf.eval(sp.wo, wi, ctx.shading, f, pdf);
    const Rgb f_rgb = f.rgb + Rgb(f.grey);  // grey lobes take the light's RGB form here
    if (f_rgb.is_black() && !f.has_spectral) return;
    ++ctx.counters.shadow;
    const Ray shadow{sp.shadow_origin(wi), wi, 0.0f, t_max, ctx.time};
    Rgb through(1.0f);
    if (!transparent_scene_) {
      if (scene_.embree().occluded(shadow)) return;
    } else {
      through = shadow_transmittance(scene_, shadow, settings_.light_paths.transparent_max_bounces, ctx.counters);
      if (through.is_black()) return;
    }
    L.rgb += f_rgb * light_rgb * through * weight;
    if (f.has_spectral) {
      ctx.spectral.coefficients_from_values(f.spectral, f_coeffs);
      ctx.spectral.basis().add_product(L.spectral, light_spectral(), f_coeffs, weight * through.luminance());
    }
  };
  for (uint32_t l = 0; l < num_lights; ++l) {
    LightSample ls;
    if (!lights[l].sample(sp.p, ctx.samples.get(whitted_light_dimension(depth, l, num_lights)), ls)) continue;
    if (dot(ls.wi, sp.ng) <= 0.0f) continue;  // below the geometric surface: no light leaks
    const float t_max = std::isinf(ls.distance) ? kInfinity : ls.distance * (1.0f - kShadowEpsilon);
    gather(ls.wi, t_max, lights[l].rgb(), [&]() -> const SampledSpectrum& { return ctx.spectral.light(l); }, ls.weight);
  }
  if (settings_.world_lighting && !world_rgb_.is_black()) {
    // Light from the world: a cosine-weighted direction, and for glossy materials also a
    // direction from the sharpest GGX lobe, combined by the balance heuristic (Veach 1997):
    // each sample contributes f cos L / (pdf_cosine + pdf_ggx).
    const Frame& frame = bsdf.frame();
    const float alpha = sp.material->glossy_alpha;
    const Vec3 wo_l = frame.to_local(sp.wo);
    auto world = [&]() -> const SampledSpectrum& { return ctx.spectral.world(); };
    auto sample_world = [&](Vec3 wi_l) {
      const Vec3 wi = frame.to_world(wi_l);
      if (!(wi_l.z > 0.0f) || dot(wi, sp.ng) <= 0.0f) return;
      const float pdf = wi_l.z * kInvPi + (alpha > 0.0f ? ggx_reflection_pdf(wo_l, wi_l, alpha) : 0.0f);
      if (pdf > 0.0f) gather(wi, kInfinity, world_rgb({sp.p, wi}, false), world, 1.0f / pdf);
    };
    sample_world(sample_cosine_hemisphere(ctx.samples.get(whitted_dimension(depth, WhittedDimension::WorldCosine, num_lights))));
    if (alpha > 0.0f) {
      const Vec2 u = ctx.samples.get(whitted_dimension(depth, WhittedDimension::WorldGlossy, num_lights));
      sample_world(reflect(wo_l, ggx_sample_half(u, alpha)));
    }
  }
}

void WhittedIntegrator::specular(const SurfacePoint& sp, const Bsdf& bsdf, int depth, Context& ctx, Radiance& L) const {
  const Vec3 wo_l = bsdf.frame().to_local(sp.wo);
  const int n = ctx.shading.n();
  const uint32_t num_lights = uint32_t(scene_.lights().size());

  // Factors on the shared mirror-reflected ray, by domain: RGB (the spectral part collapses to
  // RGB), grey (both parts scale), spectral (the RGB part becomes a spectrum).
  BsdfValue reflected;
  auto trace_refracted = [&](Vec3 wt) {
    return trace({sp.offset_origin(wt), wt, 0.0f, 1e30f, ctx.time}, depth + 1, ctx);
  };

  for (int i = 0; i < bsdf.lobe_count(); ++i) {
    const Lobe& lobe = bsdf.lobe(i);
    if (const auto* mirror = std::get_if<MirrorLobe>(&lobe)) {
      mirror->reflectance(wo_l, reflected);
    } else if (const auto* film = std::get_if<ThinFilmLobe>(&lobe); film && film->mirror()) {
      film->add_reflectance(wo_l.z, 1.0f, ctx.shading, reflected);
    } else if (const auto* glass = std::get_if<DielectricLobe>(&lobe); glass && glass->smooth()) {
      const float fr = glass->fresnel(wo_l);
      reflected.add_grey(fr * glass->transmission.scale);  // the tint colours transmission only
      Vec3 wt;
      if (fr >= 1.0f || !refract(sp.wo, sp.ns, glass->eta, wt)) continue;
      const Radiance Lt = trace_refracted(wt);
      const float kt = (1.0f - fr) * glass->transmission.scale;
      const LobeTint& tint = glass->transmission;
      if (tint.domain == LobeDomain::Spectral) {
        SampledSpectrum tint_coeffs;
        ctx.spectral.coefficients_from_values(tint.values, tint_coeffs);
        ctx.spectral.basis().add_product(L.spectral, ctx.spectral.spectral_total(Lt), tint_coeffs, kt);
      } else if (tint.domain == LobeDomain::Grey) {
        L.add_scaled(Lt, kt * tint.rgb.g);
      } else {
        L.rgb += tint.rgb * ctx.spectral_rgb_total(Lt) * kt;
      }
    } else if (const auto* dispersive = std::get_if<DispersiveDielectricLobe>(&lobe)) {
      // Reflection is spectral (Fresnel per wavelength); transmission continues for one
      // wavelength j picked uniformly, weighted by n (docs/ARCHITECTURE.md, "Dispersion").
      float eta[kMaxSpectralSamples], fr[kMaxSpectralSamples];
      dispersive->fresnel(wo_l, ctx.shading, eta, fr);
      reflected.add_spectral(fr, dispersive->transmission.scale, n);
      const Vec2 u = ctx.samples.get(whitted_dimension(depth, WhittedDimension::Dispersion, num_lights));
      const int j = std::min(n - 1, int(u.x * float(n)));
      Vec3 wt;
      if (fr[j] >= 1.0f || !refract(sp.wo, sp.ns, eta[j], wt)) continue;
      const SampledSpectrum incoming = ctx.spectral.spectral_total(trace_refracted(wt));
      const LobeTint& tint = dispersive->transmission;
      const float tint_j = (tint.domain == LobeDomain::Spectral ? tint.values[j] : tint.rgb.g) * tint.scale;
      SampledSpectrum single(ctx.spectral.basis().size(), 0.0f);
      single[j] = incoming[j] * (1.0f - fr[j]) * tint_j * float(n);
      L.add_spectral(single);
    }
  }

  if (reflected.rgb.is_black() && reflected.grey == 0.0f && !reflected.has_spectral) return;
  Vec3 wr = reflect(sp.wo, sp.ns);
  if (dot(wr, sp.ng) <= 0.0f) wr = reflect(sp.wo, sp.ng);
  const bool spectral_caller = reflected.rgb.is_black() && reflected.grey == 0.0f;
  const Radiance Lr = trace({sp.offset_origin(wr), wr, 0.0f, 1e30f, ctx.time}, depth + 1, ctx, spectral_caller);
  if (reflected.grey != 0.0f) L.add_scaled(Lr, reflected.grey);
  if (!reflected.rgb.is_black()) L.rgb += reflected.rgb * ctx.spectral_rgb_total(Lr);
  if (reflected.has_spectral) {
    SampledSpectrum factor;
    ctx.spectral.coefficients_from_values(reflected.spectral, factor);
    ctx.spectral.basis().add_product(L.spectral, ctx.spectral.spectral_total(Lr), factor, 1.0f);
  }
}

}  // namespace morpho
