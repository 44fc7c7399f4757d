#include "render/integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/limits.h"
#include "optics/fresnel.h"
#include "render/microfacet.h"

namespace morpho {
namespace {

constexpr float kShadowEpsilon = 1e-4f;  // shadow rays stop this fraction short of the light
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// Refraction of wo (pointing away from the surface) through normal n on wo's side;
// eta = n_transmitted / n_incident. False on total internal reflection.
bool refract(Vec3 wo, Vec3 n, float eta, Vec3& wt) {
  const float cos_i = dot(wo, n);
  const float sin2_t = std::max(0.0f, 1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return false;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  wt = normalize(-wo / eta + n * (cos_i / eta - cos_t));
  return true;
}

}  // namespace

struct Integrator::Context {
  const SampleStream& samples;
  SpectralSample& spectral;
  RayCounters& counters;
  uint32_t rays = 0;  // secondary rays of this camera sample (limits::kMaxRaysPerCameraSample)
  // RGB of a radiance; safe without spectral work (then there is no spectral part).
  Rgb spectral_rgb_total(const Radiance& r) const { return r.has_spectral() ? spectral.rgb_total(r) : r.rgb; }
};

// f(wo, wi) cos(theta_i) summed over the non-delta lobes, split by domain. Spectral lobes add
// their values at the evaluation wavelengths; the sum is projected once (linear).
struct Integrator::LobeSum {
  Rgb rgb;
  bool has_spectral = false;
  float values[kMaxSpectralSamples];
  void add_spectral(const float* v, float scale, int n) {
    if (!has_spectral) {
      std::fill_n(values, n, 0.0f);
      has_spectral = true;
    }
    // a * b + c, not std::fma: without -mfma that is a libm call per element (color/kernels.h).
    for (int i = 0; i < n; ++i) values[i] += v[i] * scale;
  }
};

Integrator::Integrator(const Scene& scene, const RenderSettings& settings, const SpectralScene* spectral)
    : scene_(scene), settings_(settings), spectral_scene_(spectral), world_rgb_(scene.world_radiance()) {
  const bool basis = spectral && spectral->has_basis();
  world_spectral_ = basis && (settings.mode == RenderMode::Spectral || scene.world_spectrum() != nullptr);
}

Radiance Integrator::shade_primary(const Ray& ray, const Hit& hit, const SampleStream& samples,
                                   SpectralSample& spectral, RayCounters& counters, float& coverage) const {
  Context ctx{samples, spectral, counters};
  coverage = hit.valid() ? 1.0f : 0.0f;
  if (!hit.valid()) return miss(0, ctx);
  return shade(ray, hit, 0, ctx);
}

Radiance Integrator::trace(const Ray& ray, int depth, Context& ctx, bool spectral_caller) const {
  // A ray budget per camera sample: glass inside glass doubles the rays at every bounce.
  if (++ctx.rays > limits::kMaxRaysPerCameraSample) {
    ++ctx.counters.truncated;
    return {};
  }
  Hit hit;
  ++ctx.counters.secondary;
  if (!scene_.embree().intersect(ray, hit)) return miss(depth, ctx, spectral_caller);
  return shade(ray, hit, depth, ctx);
}

Radiance Integrator::miss(int depth, Context& ctx, bool spectral_caller) const {
  Radiance r;
  if (depth == 0 && settings_.transparent) return r;  // Film > Transparent hides the world
  // The world is a light and carries both forms (Dong et al. 2006, Sec. 3): a spectral element
  // reflecting it takes its spectrum. Converting the RGB form at the element instead would give
  // the linear primaries' metamer r B_r + g B_g + b B_b, not the spectrum the world's direct
  // light (and spectral mode) uses: on a strongly varying film that is a visible colour shift.
  if (world_spectral_ || (spectral_caller && ctx.spectral.active())) r.spectral = ctx.spectral.world();
  else r.rgb = world_rgb_;
  return r;
}

bool surface_point_from_hit(const Scene& scene, const Ray& ray, const Hit& hit, SurfacePoint& sp) {
  const PreparedInstance& inst = scene.instances()[hit.instance];
  Vec3 p0, p1, p2;
  inst.mesh->triangle_vertices(hit.triangle, p0, p1, p2);
  const Vec3 ng_object = cross(p1 - p0, p2 - p0);
  p0 = inst.world_from_object.point(p0);
  p1 = inst.world_from_object.point(p1);
  p2 = inst.world_from_object.point(p2);
  const float w = 1.0f - hit.u - hit.v;
  sp.p = p0 * w + p1 * hit.u + p2 * hit.v;
  const Vec3 ng_raw = cross(p1 - p0, p2 - p0);
  // Non-finite or beyond the coordinate limit (a vertex array changed after add_mesh): no
  // ray may start there (Embree rejects origins beyond ~1.8e18).
  const float extent = std::max({std::abs(sp.p.x), std::abs(sp.p.y), std::abs(sp.p.z)});
  if (!(dot(ng_raw, ng_raw) > 0.0f) || !(extent <= limits::kMaxCoordinate)) return false;
  const Vec3 ng = normalize(ng_raw);
  // The shading normal goes through the normal matrix, as the corner normals are object space.
  Vec3 ns = normalize(inst.normal_to_world(inst.mesh->shading_normal(hit.triangle, hit.u, hit.v, ng_object)));
  if (!is_finite(ns)) ns = ng;

  sp.wo = -normalize(ray.direction);
  sp.front = dot(ng, sp.wo) >= 0.0f;
  sp.ng = sp.front ? ng : -ng;
  if (dot(ns, ng) < 0.0f) ns = -ns;  // corner normals pointing against the face
  sp.ns = sp.front ? ns : -ns;
  if (dot(sp.ns, sp.wo) <= 0.0f) sp.ns = sp.ng;  // interpolated normal facing away from the viewer
  const float scale = std::max({std::abs(sp.p.x), std::abs(sp.p.y), std::abs(sp.p.z), 1.0f});
  sp.offset = 2e-5f * scale;
  sp.material = inst.material(inst.mesh->material_slot(hit.triangle));

  // Hanika 2021, "Hacking the Shadow Terminator" (Ray Tracing Gems II, ch. 4): project p onto the
  // tangent plane of each vertex normal it lies below and interpolate, so shadow rays of coarse
  // smooth-shaded meshes leave from the curved surface the normals describe, not the flat facet.
  sp.p_shadow = sp.p;
  if (inst.terminator_offset > 0.0f && inst.mesh->has_normals()) {
    const Vec3 corners[3] = {p0, p1, p2};
    const float bary[3] = {w, hit.u, hit.v};
    Vec3 shift;
    for (int c = 0; c < 3; ++c) {
      Vec3 n = normalize(inst.normal_to_world(inst.mesh->corner_normal(hit.triangle, c)));
      if (!is_finite(n)) continue;
      if (dot(n, sp.ng) < 0.0f) n = -n;
      shift -= n * (std::min(0.0f, dot(sp.p - corners[c], n)) * bary[c]);
    }
    if (is_finite(shift)) sp.p_shadow = sp.p + shift * inst.terminator_offset;
  }
  return true;
}

Radiance Integrator::shade(const Ray& ray, const Hit& hit, int depth, Context& ctx) const {
  SurfacePoint sp;
  if (!surface_point_from_hit(scene_, ray, hit, sp)) return {};
  const Material& m = *sp.material;
  ++ctx.counters.shading;
  const bool spectral_work = ctx.spectral.active() && (m.has_spectral || m.emission_spectral.spectral());
  if (spectral_work) ++ctx.counters.spectral_shading;

  Radiance L;
  L.rgb = m.emission_rgb;
  if (m.emission_spectral.spectral() && ctx.spectral.active()) {
    L.add_spectral(ctx.spectral.emission(m.emission_spectral.spectrum), m.emission_spectral.scale);
  }
  if (m.has_lobes) direct_light(sp, depth, ctx, L);
  if (m.has_delta && depth < settings_.max_depth) specular(sp, depth, ctx, L);
  return L;
}

Rgb Integrator::reduced_film(const FilmElement& film, float c) const {
  if (film.reduction == SpectralReduction::ThreeWavelengths) {
    float r[3];
    spectral_scene_->film_rgb3(film.film).reflectance(c, r);
    return Rgb(r[0], r[1], r[2]) * film.tint.rgb;
  }
  const PreparedThinFilm& prepared = spectral_scene_->film_integrated(film.film);
  float values[kMaxSpectralSamples];
  prepared.reflectance(c, {values, prepared.value_count()});
  const std::span<const Rgb> w = spectral_scene_->integration_weights();
  Rgb sum;
  for (size_t i = 0; i < w.size(); ++i) sum += w[i] * values[i];
  return sum * film.tint.rgb;
}

void Integrator::eval_lobes(const SurfacePoint& sp, const Frame& frame, Vec3 wi, Context& ctx, LobeSum& sum) const {
  const Vec3 wo_l = frame.to_local(sp.wo), wi_l = frame.to_local(wi);
  if (wi_l.z <= 0.0f || wo_l.z <= 0.0f) return;
  const int n = ctx.spectral.active() ? int(ctx.spectral.evaluation_wavelengths().size()) : 0;
  float values[kMaxSpectralSamples];
  for (const Element& element : sp.material->elements) {
    if (const auto* d = std::get_if<DiffuseElement>(&element)) {
      const float shape = wi_l.z * kInvPi;
      if (d->albedo.spectral()) sum.add_spectral(ctx.spectral.reflectance_values(d->albedo.spectrum), shape * d->albedo.scale, n);
      else sum.rgb += d->albedo.rgb * (shape * d->albedo.scale);
    } else if (const auto* g = std::get_if<GlossyElement>(&element)) {
      float cos_h;
      const float shape = ggx_reflection_shape(wo_l, wi_l, g->alpha, cos_h);
      if (!(shape > 0.0f)) continue;
      if (g->tint.spectral()) {
        const float* tint = ctx.spectral.reflectance_values(g->tint.spectrum);
        for (int i = 0; i < n; ++i) values[i] = scalar_reflectance(tint[i], g->fresnel, g->ior, cos_h);
        sum.add_spectral(values, shape * g->tint.scale, n);
      } else {
        sum.rgb += rgb_reflectance(g->tint, g->fresnel, g->ior, cos_h) * shape;
      }
    } else if (const auto* f = std::get_if<FilmElement>(&element); f && f->alpha >= kMinGlossyAlpha) {
      float cos_h;
      const float shape = ggx_reflection_shape(wo_l, wi_l, f->alpha, cos_h);
      if (!(shape > 0.0f)) continue;
      if (f->reduction != SpectralReduction::None) {
        sum.rgb += reduced_film(*f, cos_h) * shape;
        continue;
      }
      ctx.spectral.film_values(f->film, cos_h, values);
      if (f->tint.spectral()) {
        const float* tint = ctx.spectral.reflectance_values(f->tint.spectrum);
        for (int i = 0; i < n; ++i) values[i] *= tint[i];
        sum.add_spectral(values, shape * f->tint.scale, n);
      } else {
        sum.add_spectral(values, shape * f->tint.rgb.g * f->tint.scale, n);  // a grey factor on the film
      }
    }
  }
}

void Integrator::direct_light(const SurfacePoint& sp, int depth, Context& ctx, Radiance& L) const {
  const Frame frame = Frame::from_normal(sp.ns);
  const auto& lights = scene_.lights();
  const uint32_t dims_per_depth = uint32_t(lights.size()) + 3;
  SampledSpectrum f_coeffs;
  auto gather = [&](Vec3 wi, float t_max, const Rgb& light_rgb, auto&& light_spectral, float weight) {
    LobeSum f;
    eval_lobes(sp, frame, wi, ctx, f);
    if (f.rgb.is_black() && !f.has_spectral) return;
    ++ctx.counters.shadow;
    if (scene_.embree().occluded({sp.shadow_origin(wi), wi, 0.0f, t_max})) return;
    L.rgb += f.rgb * light_rgb * weight;
    if (f.has_spectral) {
      ctx.spectral.coefficients_from_values(f.values, f_coeffs);
      ctx.spectral.basis().add_product(L.spectral, light_spectral(), f_coeffs, weight);
    }
  };
  for (size_t l = 0; l < lights.size(); ++l) {
    LightSample ls;
    if (!lights[l].sample(sp.p, ctx.samples.get(1 + depth * dims_per_depth + uint32_t(l)), ls)) continue;
    if (dot(ls.wi, sp.ng) <= 0.0f) continue;  // below the geometric surface: no light leaks
    const float t_max = std::isinf(ls.distance) ? kInfinity : ls.distance * (1.0f - kShadowEpsilon);
    gather(ls.wi, t_max, lights[l].rgb(), [&]() -> const SampledSpectrum& { return ctx.spectral.light(l); }, ls.weight);
  }
  if (settings_.world_lighting && !world_rgb_.is_black()) {
    // Light from the world: a cosine-weighted direction, and for glossy materials also a
    // direction from the sharpest GGX lobe, combined by the balance heuristic (Veach 1997):
    // each sample contributes f cos L / (pdf_cosine + pdf_ggx).
    const float alpha = sp.material->glossy_alpha;
    const Vec3 wo_l = frame.to_local(sp.wo);
    auto world = [&]() -> const SampledSpectrum& { return ctx.spectral.world(); };
    auto sample_world = [&](Vec3 wi_l) {
      const Vec3 wi = frame.to_world(wi_l);
      if (!(wi_l.z > 0.0f) || dot(wi, sp.ng) <= 0.0f) return;
      const float pdf = wi_l.z * kInvPi + (alpha > 0.0f ? ggx_reflection_pdf(wo_l, wi_l, alpha) : 0.0f);
      if (pdf > 0.0f) gather(wi, kInfinity, world_rgb_, world, 1.0f / pdf);
    };
    const uint32_t base = 1 + depth * dims_per_depth + uint32_t(lights.size());
    sample_world(sample_cosine_hemisphere(ctx.samples.get(base)));
    if (alpha > 0.0f) sample_world(reflect(wo_l, ggx_sample_half(ctx.samples.get(base + 1), alpha)));
  }
}

void Integrator::specular(const SurfacePoint& sp, int depth, Context& ctx, Radiance& L) const {
  const float cos_o = dot(sp.wo, sp.ns);
  const int n = ctx.spectral.active() ? int(ctx.spectral.evaluation_wavelengths().size()) : 0;
  // The last dimension of this depth's block (lights, world cosine, world GGX, dispersion).
  const uint32_t dispersion_dim = 1 + uint32_t(depth) * (uint32_t(scene_.lights().size()) + 3) + uint32_t(scene_.lights().size()) + 2;

  // Factors on the shared mirror-reflected ray, by domain: RGB (the spectral part collapses to
  // RGB), grey (both parts scale), spectral (the RGB part becomes a spectrum).
  Rgb reflect_rgb;
  float reflect_grey = 0.0f;
  LobeSum reflect_spectral;
  float values[kMaxSpectralSamples];

  for (const Element& element : sp.material->elements) {
    if (const auto* mirror = std::get_if<MirrorElement>(&element)) {
      if (mirror->tint.spectral()) {
        const float* tint = ctx.spectral.reflectance_values(mirror->tint.spectrum);
        for (int i = 0; i < n; ++i) values[i] = scalar_reflectance(tint[i], mirror->fresnel, mirror->ior, cos_o);
        reflect_spectral.add_spectral(values, mirror->tint.scale, n);
      } else if (is_achromatic(element)) {
        reflect_grey += rgb_reflectance(mirror->tint, mirror->fresnel, mirror->ior, cos_o).g;
      } else {
        reflect_rgb += rgb_reflectance(mirror->tint, mirror->fresnel, mirror->ior, cos_o);
      }
    } else if (const auto* film = std::get_if<FilmElement>(&element); film && film->alpha < kMinGlossyAlpha) {
      if (film->reduction != SpectralReduction::None) {
        reflect_rgb += reduced_film(*film, cos_o);
        continue;
      }
      ctx.spectral.film_values(film->film, cos_o, values);
      if (film->tint.spectral()) {
        const float* tint = ctx.spectral.reflectance_values(film->tint.spectrum);
        for (int i = 0; i < n; ++i) values[i] *= tint[i];
        reflect_spectral.add_spectral(values, film->tint.scale, n);
      } else {
        reflect_spectral.add_spectral(values, film->tint.rgb.g * film->tint.scale, n);
      }
    } else if (const auto* glass = std::get_if<GlassElement>(&element)) {
      const float eta = sp.front ? glass->ior : 1.0f / glass->ior;
      const bool dispersive = glass->dispersion >= 0 && ctx.spectral.active() &&
                              ctx.spectral.basis().representation() != SpectralRepresentation::Composite;
      if (!dispersive) {
        const float fr = fresnel_dielectric(cos_o, eta);
        reflect_grey += fr * glass->tint.scale;  // the tint colours transmission only
        Vec3 wt;
        if (fr >= 1.0f || !refract(sp.wo, sp.ns, eta, wt)) continue;
        const Radiance Lt = trace({sp.offset_origin(wt), wt, 0.0f, 1e30f}, depth + 1, ctx);
        const float kt = (1.0f - fr) * glass->tint.scale;
        if (glass->tint.spectral()) {
          ctx.spectral.basis().add_product(L.spectral, ctx.spectral.spectral_total(Lt),
                                           ctx.spectral.reflectance(glass->tint.spectrum), kt);
        } else if (is_achromatic(element)) {
          L.add_scaled(Lt, kt * glass->tint.rgb.g);
        } else {
          L.rgb += glass->tint.rgb * ctx.spectral_rgb_total(Lt) * kt;
        }
        continue;
      }
      // Dispersion (spectral dielectric): reflection is spectral (Fresnel per wavelength); the
      // refracted direction depends on the wavelength, so transmission continues as a
      // single-wavelength path for one wavelength j picked uniformly, weighted by n so the
      // estimator stays unbiased (documented in docs/ARCHITECTURE.md).
      const std::span<const float> lambda = ctx.spectral.evaluation_wavelengths();
      const RefractiveIndex& index = scene_.dispersions()[size_t(glass->dispersion)];
      for (int i = 0; i < n; ++i) {
        const float ni = float(index.at(lambda[size_t(i)]).real());
        values[i] = fresnel_dielectric(cos_o, sp.front ? ni : 1.0f / ni);
      }
      reflect_spectral.add_spectral(values, glass->tint.scale, n);
      const int j = std::min(n - 1, int(ctx.samples.get(dispersion_dim).x * float(n)));
      const float nj = float(index.at(lambda[size_t(j)]).real());
      const float eta_j = sp.front ? nj : 1.0f / nj;
      Vec3 wt;
      if (values[j] >= 1.0f || !refract(sp.wo, sp.ns, eta_j, wt)) continue;
      const Radiance Lt = trace({sp.offset_origin(wt), wt, 0.0f, 1e30f}, depth + 1, ctx);
      const SampledSpectrum incoming = ctx.spectral.spectral_total(Lt);
      const float tint_j = (glass->tint.spectral() ? ctx.spectral.reflectance_values(glass->tint.spectrum)[j] : glass->tint.rgb.g) *
                           glass->tint.scale;
      SampledSpectrum single(ctx.spectral.basis().size(), 0.0f);
      single[j] = incoming[j] * (1.0f - values[j]) * tint_j * float(n);
      L.add_spectral(single);
    }
  }

  if (reflect_rgb.is_black() && reflect_grey == 0.0f && !reflect_spectral.has_spectral) return;
  Vec3 wr = reflect(sp.wo, sp.ns);
  if (dot(wr, sp.ng) <= 0.0f) wr = reflect(sp.wo, sp.ng);
  const bool spectral_caller = reflect_rgb.is_black() && reflect_grey == 0.0f;
  const Radiance Lr = trace({sp.offset_origin(wr), wr, 0.0f, 1e30f}, depth + 1, ctx, spectral_caller);
  if (reflect_grey != 0.0f) L.add_scaled(Lr, reflect_grey);
  if (!reflect_rgb.is_black()) L.rgb += reflect_rgb * ctx.spectral_rgb_total(Lr);
  if (reflect_spectral.has_spectral) {
    SampledSpectrum factor;
    ctx.spectral.coefficients_from_values(reflect_spectral.values, factor);
    ctx.spectral.basis().add_product(L.spectral, ctx.spectral.spectral_total(Lr), factor, 1.0f);
  }
}

}  // namespace morpho
