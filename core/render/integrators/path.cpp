#include "render/integrators/path.h"

#include <cmath>
#include <limits>

#include "render/bsdf/bsdf_at.h"
#include "render/bsdf/lobe_kind.h"
#include "render/integrators/bounce_limits.h"
#include "render/integrators/path_state.h"
#include "render/integrators/transparency.h"
#include "render/render_mode.h"
#include "shading/hit_context.h"

namespace morpho {
namespace {

constexpr float kShadowEpsilon = 1e-4f;  // shadow rays stop this fraction short of the light
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// Veach 1997, eq. 9.13 (beta = 2), for one sample of each strategy.
float power_heuristic(float pdf_a, float pdf_b) {
  const float a = pdf_a * pdf_a, b = pdf_b * pdf_b;
  return a > 0.0f ? a / (a + b) : 0.0f;
}

// Per-thread storage of recorded vertices, grown on first use and reused (no allocation per sample).
std::vector<PathVertexRecord>& thread_records() {
  thread_local std::vector<PathVertexRecord> records;
  return records;
}

// The MIS weight of a light reached by a BSDF ray (prev_pdf) that the light sampler would have
// picked with density light_pdf, and of a next-event sample, per the direct light strategy.
float forward_weight(const LightPathSettings& lp, bool prev_delta, float prev_pdf, float light_pdf) {
  if (prev_delta) return 1.0f;  // camera ray or delta lobe: next-event estimation cannot reach it
  switch (lp.direct_light) {
    case LightPathSettings::DirectLight::MultipleImportance: return light_pdf > 0.0f ? power_heuristic(prev_pdf, light_pdf) : 1.0f;
    case LightPathSettings::DirectLight::NextEventOnly: return light_pdf > 0.0f ? 0.0f : 1.0f;
    case LightPathSettings::DirectLight::ForwardOnly: return 1.0f;
  }
  return 1.0f;
}

float next_event_weight(const LightPathSettings& lp, bool delta_light, float light_pdf, float bsdf_pdf) {
  if (delta_light) return 1.0f;  // BSDF sampling cannot reach it
  switch (lp.direct_light) {
    case LightPathSettings::DirectLight::MultipleImportance: return power_heuristic(light_pdf, bsdf_pdf);
    case LightPathSettings::DirectLight::NextEventOnly: return 1.0f;
    case LightPathSettings::DirectLight::ForwardOnly: return 0.0f;
  }
  return 1.0f;
}

}  // namespace

PathIntegrator::PathIntegrator(const Scene& scene, const RenderSettings& settings, const SpectralScene* spectral)
    : scene_(scene),
      settings_(settings),
      spectral_scene_(spectral),
      lights_(scene, settings.world_lighting, settings.world_map_resolution),
      world_rgb_(scene.world_radiance()),
      world_program_(scene.world_program()) {
  spectral_mode_ = settings.mode == RenderMode::Spectral;
  transparent_scene_ = scene_has_transparency(scene);
  world_spectral_source_ = spectral_mode_ || scene.world_spectrum() != nullptr;
  for (uint32_t l = 0; l < scene.lights().size(); ++l) {
    const Light& light = scene.lights()[l];
    lamp_spectral_source_.push_back(spectral_mode_ || light.spectrum() != nullptr);
    // Only lamps with a size can be hit (delta lamps only by next-event estimation).
    const bool sized = light.type() == LightType::Area ? light.area() > 0.0f
                       : light.type() == LightType::Sun ? light.tan_half_angle() > 0.0f
                                                        : light.radius() > 0.0f;
    if (sized && !light.rgb().is_black()) {
      hittable_lamps_.push_back(l);
      camera_sees_lamps_ = camera_sees_lamps_ || light.visible_camera();
    }
  }
  for (const Material* m : scene.shading_materials()) {
    const bool spectral_emission = m->emission_spectral.spectral() && size_t(m->emission_spectral.spectrum) < scene.spectra().size();
    spectral_emission_rgb_.push_back(spectral_emission ? rgb_from_emission(scene.spectra()[size_t(m->emission_spectral.spectrum)]) : Rgb());
  }
  {
    // A constant colour's lobe_tint reads nothing of the camera sample: any context gives the
    // lobes every sample's bsdf_at would build.
    SpectralSample probe(spectral);
    ShadingContext ctx(probe, spectral);
    for (const Material* m : scene.shading_materials()) {
      constant_lobes_.push_back(has_constant_lobes(*m) ? std::optional<Bsdf>(constant_lobes(*m, ctx)) : std::nullopt);
      primary_lobes_.push_back(constant_lobes_.back() ? primary_lobes(*constant_lobes_.back(), ctx, probe) : PrimaryLobes{});
    }
  }
  // A constant world gives every escaping camera ray the same radiance when the spectral sample
  // draws no wavelengths (every basis but Hero): computed once here, by the same operations.
  if (!world_program_) {
    SpectralSample probe(spectral);
    if (!probe.draws_wavelengths()) {
      constant_camera_miss_ = camera_miss(Ray{}, probe);
    }
  }
}

Rgb PathIntegrator::world_rgb(Vec3 origin, Vec3 direction, bool camera_ray) const {
  return world_program_ ? world_rgb_towards(scene_, origin, direction, camera_ray) : world_rgb_;
}

void PathIntegrator::add_world_light(SpectralSample& spectral, bool spectral_form, const Ray& ray, bool camera_ray,
                                     PathRadiance& C, float scale) const {
  if (!world_program_) {
    C.add_light(world_rgb_, spectral_form ? &spectral.world() : nullptr, world_spectral_source_, scale);
    return;
  }
  // A world program (HDR, sky gradient): its radiance towards this direction, and its spectral
  // form upsampled per direction (Jakob-Hanika) where one is needed.
  const Rgb rgb = world_rgb(ray.origin, ray.direction, camera_ray);
  if (spectral_form) {
    const SampledSpectrum form = spectral.spectral_from_rgb(rgb);
    C.add_light(rgb, &form, world_spectral_source_, scale);
  } else {
    C.add_light(rgb, nullptr, world_spectral_source_, scale);
  }
}

void PathIntegrator::add_source_light(Path& path, PathRadiance& C, LightKind kind, uint32_t index,
                                      const Material* material, const Ray& ray, float scale) const {
  switch (kind) {
    case LightKind::Lamp: {
      const bool source = lamp_spectral_source_[index] != 0;
      C.add_light(scene_.lights()[index].rgb(), path.need_spectral_form(source) ? &path.spectral.light(index) : nullptr, source, scale);
      return;
    }
    case LightKind::World:
      add_world_light(path.spectral, path.need_spectral_form(world_spectral_source_), ray, path.vertex == 0, C, scale);
      return;
    case LightKind::Triangle: {
      if (!material->emission_rgb.is_black()) {
        const bool spectral = path.need_spectral_form(spectral_mode_) && material->id >= 0;
        if (spectral && material->emission_per_hit) {
          // Node-driven emission: this hit's colour, upsampled here (Jakob-Hanika).
          const SampledSpectrum form = path.spectral.spectral_from_rgb(material->emission_rgb);
          C.add_light(material->emission_rgb, &form, spectral_mode_, scale);
        } else {
          C.add_light(material->emission_rgb, spectral ? &path.spectral.material_emission(material->id) : nullptr, spectral_mode_,
                      scale);
        }
      }
      const Tint& t = material->emission_spectral;
      if (t.spectral() && path.spectral_active && material->id >= 0) {
        C.add_light(spectral_emission_rgb_[size_t(material->id)], &path.spectral.emission(t.spectrum), true, scale * t.scale);
      }
      return;
    }
  }
}

Rgb PathIntegrator::source_rgb(Vec3 p, const LightChoice& light) const {
  switch (light.kind) {
    case LightKind::Lamp: return scene_.lights()[light.index].rgb();
    case LightKind::World: return world_rgb(p, light.sample.wi, false);
    case LightKind::Triangle: {
      const Material& m = *light.material;
      return m.emission_spectral.spectral() && m.id >= 0 ? m.emission_rgb + spectral_emission_rgb_[size_t(m.id)] * m.emission_spectral.scale
                                                         : m.emission_rgb;
    }
  }
  return {};
}

void PathIntegrator::add_source_spectrum(Path& path, Vec3 p, const LightChoice& light, SampledSpectrum& out) const {
  switch (light.kind) {
    case LightKind::Lamp: out = path.spectral.light(light.index); return;
    case LightKind::World:
      out = world_program_ ? path.spectral.spectral_from_rgb(world_rgb(p, light.sample.wi, false)) : path.spectral.world();
      return;
    case LightKind::Triangle: {
      const Material& m = *light.material;
      out = SampledSpectrum(path.spectral.basis().size(), 0.0f);
      if (m.id < 0) return;
      if (!m.emission_rgb.is_black()) {
        out += m.emission_per_hit ? path.spectral.spectral_from_rgb(m.emission_rgb) : path.spectral.material_emission(m.id);
      }
      if (m.emission_spectral.spectral()) out.add_scaled(path.spectral.emission(m.emission_spectral.spectrum), m.emission_spectral.scale);
      return;
    }
  }
}

float PathIntegrator::clamp_contribution(Rgb proxy, const HybridFold& fold, PathRadiance& C, int clamp_bounce) const {
  const float clamp = clamp_bounce > 0 ? settings_.light_paths.sample_clamp_indirect : settings_.light_paths.sample_clamp_direct;
  if (!(clamp > 0.0f)) return 1.0f;
  const Rgb estimate = proxy * fold.rgb_total(C);
  const float sum = std::abs(estimate.r) + std::abs(estimate.g) + std::abs(estimate.b);
  const float limit = 3.0f * clamp;
  if (!(sum > limit)) return 1.0f;
  const float clamp_scale = limit / sum;
  C.scale(clamp_scale);
  return clamp_scale;
}

void PathIntegrator::add_contribution(Path& path, PathRadiance& C, int clamp_bounce, CameraSeen seen,
                                      PathRadiance* by_kind) const {
  // Cycles' film_clamp_light: the sum of the contribution's RGB channels at most 3 * clamp. The
  // pixel's RGB is estimated with the RGB proxy of the throughput (exact on RGB paths).
  const float clamp_scale = clamp_contribution(path.proxy, path.fold, C, clamp_bounce);
  // A light pass that takes C as Combined does gets Combined's increment (LightPassAccounting::add).
  Radiance* pass = path.light_passes.active() ? path.light_passes.add(path, C, clamp_bounce, seen, by_kind, clamp_scale) : nullptr;
  if (path.recording) path.record().contribution.add(C);
  else if (pass) path.fold.add_through_prefix(C, path.beta, path.grey, path.pixel, *pass);
  else path.fold.add_through_prefix(C, path.beta, path.grey, path.pixel);
}

void PathIntegrator::add_lamp_hits(Path& path, const Ray& ray, float t_max) const {
  // Lamps in front of the surface; suns only where the ray escapes (t_max infinite). As in
  // Cycles 3.4 (measured in Blender 3.4.1: area, point and sun lamps show in mirrors, not to the
  // camera), camera rays see only lamps whose object is visible to the camera (Blender's
  // Visibility > Camera, off by default for lights).
  // Every path segment comes here and ~1 % of them hit a lamp (box room: 3,051 of 463,768), so
  // the loop stays lean and the contribution is made out of line (add_lamp_hit, whose
  // PathRadiance frame is 5.5 KB); a camera ray with no lamp shown to the camera skips the loop.
  const bool camera_ray = path.vertex == 0;
  if (camera_ray && !camera_sees_lamps_) return;
  const std::vector<Light>& lamps = scene_.lights();
  for (uint32_t l : hittable_lamps_) {
    if (camera_ray && !lamps[l].visible_camera()) continue;
    LampSample hit;
    if (path.pass_distance > 0.0f) {
      // Through transparent surfaces: the lamp's density is the one next-event estimation had at
      // the scattering vertex, so intersect from there and keep the part of this segment.
      const Vec3 origin = ray.origin - ray.direction * path.pass_distance;
      if (!intersect_lamp(lamps[l], origin, ray.direction, t_max + path.pass_distance, hit)) continue;
      if (hit.distance < path.pass_distance) continue;  // before the surface just passed: counted then
    } else if (!intersect_lamp(lamps[l], ray.origin, ray.direction, t_max, hit)) {
      continue;
    }
    add_lamp_hit(path, ray, l, hit);
  }
}

void PathIntegrator::add_lamp_hit(Path& path, const Ray& ray, uint32_t lamp, const LampSample& hit) const {
  const float mis = forward_weight(settings_.light_paths, path.prev_delta, path.prev_pdf, lights_.lamp_pmf(lamp) * hit.pdf);
  PathRadiance C;
  add_source_light(path, C, LightKind::Lamp, lamp, nullptr, ray, hit.emission * mis);
  add_contribution(path, C, path.vertex - 1);
}

void PathIntegrator::add_miss(Path& path, const Ray& ray) const {
  const bool camera = path.vertex == 0;
  if (camera && settings_.transparent) return;  // Film > Transparent hides the world
  // The world shows to the camera and through specular chains; after other bounces only when it
  // lights the scene (world_lighting).
  const bool world_visible = settings_.world_lighting || path.specular_chain;
  if (world_visible && !world_rgb_.is_black()) {
    const float mis =
        forward_weight(settings_.light_paths, path.prev_delta, path.prev_pdf, lights_.world_pmf() * lights_.world_pdf(ray.direction));
    PathRadiance C;
    add_source_light(path, C, LightKind::World, 0, nullptr, ray, mis);
    add_contribution(path, C, path.vertex - 1, CameraSeen::Environment);
  }
}

void PathIntegrator::add_surface_emission(Path& path, const SurfacePoint& sp) const {
  const Material& m = *sp.material;
  if (!m.emissive()) return;
  float pdf = 0.0f;
  if (!path.prev_delta) {
    const uint32_t light = lights_.triangle_light(sp.instance, sp.triangle);
    if (light != SceneLights::kNone) {
      pdf = lights_.triangle_pmf(light) * SceneLights::triangle_pdf(lights_.triangle_at(light, path.time), path.prev_p, sp.p);
    }
  }
  const float mis = forward_weight(settings_.light_paths, path.prev_delta, path.prev_pdf, pdf);
  PathRadiance C;
  add_source_light(path, C, LightKind::Triangle, 0, &m, Ray{sp.p, -sp.wo, 0.0f, 1e30f, path.time}, mis);
  add_contribution(path, C, path.vertex - 1);
}

void PathIntegrator::next_event(Path& path, const SurfacePoint& sp, const Bsdf& bsdf, ShadingContext& ctx) const {
  LightChoice light;
  const int k = path.vertex;
  if (!lights_.sample(sp.p, path.time, path.samples.get_1d(k, PathDimension::LightSelect), path.samples.get(k, PathDimension::LightPoint),
                      light)) {
    return;
  }
  const LampSample& ls = light.sample;
  if (light.kind == LightKind::Triangle && light.material->program) {
    // Node-driven emission: the material as seen at the sampled point (the vertex's own per-hit
    // material lives in scratch 0, the light point's in scratch 1).
    const EmissiveTriangle& t = lights_.triangle(light.index);
    const Ray to_light{sp.p, ls.wi, 0.0f, 1e30f, path.time};
    Hit at;
    at.instance = t.instance;
    at.triangle = t.triangle;
    at.u = light.b1;
    at.v = light.b2;
    at.t = ls.distance;
    SurfacePoint lp;
    if (!surface_point_from_hit(scene_, to_light, at, lp)) return;
    apply_material_inputs(scene_, to_light, false, lp, shading_scratch(1));
    light.material = lp.material;
  }
  BsdfValue f;
  float bsdf_pdf;
  // At the camera's hit the light passes need f split by lobe kind (where its lobes have several).
  const bool split = path.light_passes.split_by_kind() && k == 0;
  BsdfValue f_kind[kLobeKindCount];
  bsdf.eval(sp.wo, ls.wi, ctx, f, bsdf_pdf, split ? f_kind : nullptr);
  if (f.is_black()) return;
  const float light_pdf = light.pmf * ls.pdf;
  const float mis = next_event_weight(settings_.light_paths, ls.delta, light_pdf, bsdf_pdf);
  const float scale = ls.emission * mis * path.rr_scale / (ls.delta ? light.pmf : light_pdf);
  if (!(scale > 0.0f)) return;

  // RGB lobes take the source's RGB form, spectral lobes its spectral form; next-event lobes are
  // never delta, so grey lobes gather as RGB lobes do (see the continuation below).
  const Rgb source = source_rgb(sp.p, light);
  SampledSpectrum form;
  auto gathered = [&](const BsdfValue& fv, PathRadiance& C) {
    C.rgb = (fv.rgb + Rgb(fv.grey)) * source * scale;
    if (fv.has_spectral) {
      SampledSpectrum lobe;
      path.spectral.coefficients_from_values(fv.spectral, lobe);
      if (form.size() == 0) add_source_spectrum(path, sp.p, light, form);
      path.spectral.basis().add_product(C.spectral, form, lobe, scale);
    }
  };
  PathRadiance C;
  gathered(f, C);
  if (C.is_black()) return;

  ++path.counters.shadow;
  // The shadow ray leaves from the offset origin (against self-intersection, and moved towards
  // the smooth surface: up to ~1e-4 of a sphere's radius). Towards a point on a light it is aimed
  // at that point and stops a fraction short of it: with the light's distance measured from sp.p
  // instead, an origin moved towards the light puts the ray's end past the point, onto the
  // emitting triangle itself (an emissive mesh within ~0.2 m lit nothing by next-event
  // estimation). Lamps are not geometry; suns are directions.
  const Vec3 origin = sp.shadow_origin(ls.wi);
  Ray shadow{origin, ls.wi, 0.0f, kInfinity, path.time};
  if (!std::isinf(ls.distance)) {
    shadow.direction = sp.p + ls.wi * ls.distance - origin;  // t = 1 at the light point
    shadow.t_max = 1.0f - kShadowEpsilon;
  }
  if (path.counters.log) path.counters.log->occluded.push_back(shadow);
  const Rgb through = shadow_transmittance(path, shadow);
  if (through.is_black()) return;
  const bool filtered = through.r != 1.0f || through.g != 1.0f || through.b != 1.0f;
  if (filtered) C.filter(through);
  if (!split) {
    add_contribution(path, C, k);
    return;
  }
  PathRadiance C_kind[kLobeKindCount];
  for (int i = 0; i < kLobeKindCount; ++i) {
    // A kind the hit has no lobe of gathers 0 (no spectral values, RGB and grey 0: C stays
    // black), which LightPassAccounting::add skips as black: nothing to gather or filter. Most
    // camera hits have lobes of one or two of the three kinds.
    const BsdfValue& fk = f_kind[i];
    if (!fk.has_spectral && fk.rgb.is_black() && fk.grey == 0.0f) continue;
    gathered(fk, C_kind[i]);
    if (filtered) C_kind[i].filter(through);
  }
  add_contribution(path, C, k, CameraSeen::Emission, C_kind);
}

Rgb PathIntegrator::shadow_transmittance(Path& path, const Ray& shadow) const {
  if (!transparent_scene_) return scene_.embree().occluded(shadow) ? Rgb() : Rgb(1.0f);
  return morpho::shadow_transmittance(scene_, shadow, settings_.light_paths.transparent_max_bounces, path.counters);
}

bool PathIntegrator::pass_through(Path& path, const SurfacePoint& sp, bool must_pass, Ray& ray) const {
  const Rgb& transparency = sp.material->transparency;
  if (transparency.is_black()) return false;
  // Pass with probability min(1, mean transparency) (Cycles picks the transparent closure by its
  // sample weight; for Principled Alpha that is 1 - alpha), always where the rest cannot continue.
  const float mean = (transparency.r + transparency.g + transparency.b) / 3.0f;
  float p = must_pass ? 1.0f : std::min(1.0f, mean);
  if (p < 1.0f) {
    const float u = path.samples.get_1d(transparent_dimension(path.bounces.transparent));
    if (u >= p) {
      // Scatter here: the rest of the surface, weighted 1 / (1 - p), as Russian roulette does.
      const float scale = 1.0f / (1.0f - p);
      path.proxy = path.proxy * scale;
      if (path.recording) {
        path.rr_scale *= scale;
      } else {
        path.beta = path.beta * scale;
        path.grey *= scale;
        path.light_passes.scale_throughputs(Rgb(scale), scale);
      }
      return false;
    }
  }
  // Straight through: a delta event, so a grey transparency passes both parts of the light (an
  // iridescent beetle behind a leaf's cut-out stays spectral), a coloured one filters as RGB.
  const Rgb factor = transparency * (path.rr_scale / p);
  const bool grey = transparency.r == transparency.g && transparency.g == transparency.b;
  if (path.recording) {
    PathFactor& T = path.record().factor;
    T.rgb = grey ? Rgb() : factor;
    T.grey = grey ? factor.g : 0.0f;
    path.proxy = path.proxy * factor;
  } else {
    path.beta = path.beta * factor;
    path.grey = grey ? path.grey * factor.g : 0.0f;
    path.proxy = path.beta;
    // The light passes' per-kind throughputs follow beta through the crossing (after the
    // camera's hit; before it they are set from beta at that event).
    path.light_passes.scale_throughputs(factor, grey ? factor.g : 0.0f);
  }
  path.bounces.next_transparent(settings_.light_paths);
  const Vec3 origin = sp.offset_origin(ray.direction);
  path.pass_distance += length(origin - ray.origin);
  ray.origin = origin;
  return true;
}

Radiance PathIntegrator::shade_camera_miss(const Ray& camera_ray, SpectralSample& spectral) const {
  return constant_camera_miss_ ? *constant_camera_miss_ : camera_miss(camera_ray, spectral);
}

Radiance PathIntegrator::camera_miss(const Ray& camera_ray, SpectralSample& spectral) const {
  // What shade_primary's loop does for a camera ray that escapes, with no light passes and no
  // lamp the camera can see (add_lamp_hits adds nothing), operation for operation: add_miss at
  // vertex 0 (MIS weight 1 after the camera), add_contribution with the path's initial state
  // (proxy and beta 1, grey 1, not recording). The same floats, without the path's state.
  Radiance pixel;
  if (settings_.transparent || world_rgb_.is_black()) return pixel;
  Ray ray = camera_ray;
  ray.direction = normalize(camera_ray.direction);
  const bool spectral_form = spectral.active() && world_spectral_source_;  // PathState::need_spectral_form, grey 1
  PathRadiance C;
  add_world_light(spectral, spectral_form, ray, true, C, 1.0f);
  HybridFold fold(spectral, settings_.rgb_to_spectrum);
  clamp_contribution(Rgb(1.0f, 1.0f, 1.0f), fold, C, -1);
  fold.add_through_prefix(C, Rgb(1.0f, 1.0f, 1.0f), 1.0f, pixel);
  return pixel;
}

Radiance PathIntegrator::shade_primary(const Ray& camera_ray, const Hit& camera_hit, const SampleStream& samples,
                                       SpectralSample& spectral, RayCounters& counters, float& coverage,
                                       PassContributions* passes) const {
  // Passes that only read the camera hit's normals change nothing for a miss.
  if (!camera_hit.valid() && (passes == nullptr || !passes->any()) && !camera_sees_lamps_) {
    coverage = 0.0f;
    return shade_camera_miss(camera_ray, spectral);
  }
  coverage = camera_hit.valid() ? 1.0f : 0.0f;
  Path path(samples, spectral, counters, spectral_scene_, settings_.rgb_to_spectrum, camera_ray.time, thread_records);
  path.light_passes.begin(passes);
  const LightPathSettings& limits = settings_.light_paths;

  Ray ray = camera_ray;
  ray.direction = normalize(camera_ray.direction);
  Hit hit = camera_hit;
  const float camera_scale = length(camera_ray.direction);  // hit.t is in units of the camera ray's direction
  float hit_distance = hit.valid() ? hit.t * camera_scale : kInfinity;
  auto trace_on = [&](const Ray& next, Hit& next_hit, float& distance) {
    ++counters.secondary;
    if (counters.log) counters.log->intersect.push_back(next);
    next_hit = Hit();
    distance = scene_.embree().intersect(next, next_hit) ? next_hit.t : kInfinity;
  };

  // The camera hit's normals for the Normal pass (render/camera_hit_normals.h): from the loop's
  // first point, the camera ray's hit.
  bool camera_normals = passes && passes->wants_camera_normals();
  for (;;) {
    if (path.recording) path.push_record();
    add_lamp_hits(path, ray, hit_distance);
    if (!hit.valid()) {
      // Seen by the camera through transparent surfaces only: that much of the pixel is not
      // covered (Film > Transparent's alpha), as Cycles' transparent pass counts it.
      if (path.vertex == 0 && coverage > 0.0f) {
        coverage = std::max(0.0f, 1.0f - (path.proxy.r + path.proxy.g + path.proxy.b) / 3.0f);
      }
      add_miss(path, ray);
      break;
    }
    SurfacePoint sp;
    if (camera_normals) {
      camera_normals = false;
      if (!surface_point_with_globals_from_hit(scene_, ray, hit, sp)) break;
      passes->set_camera_normals(sp.n_interpolated, sp.ng);
    } else if (!surface_point_from_hit(scene_, ray, hit, sp)) {
      break;
    }
    // Node inputs (textures, normal maps): evaluated once per vertex; the emission, bsdf_at and so
    // every lobe of this vertex (next-event, continuation, MIS pdfs) use this point's values.
    // Without a program there is nothing to apply, and the thread's scratch (a thread_local in
    // a shared library: a __tls_get_addr call) is not looked up.
    if (sp.material->program) apply_material_inputs(scene_, ray, path.vertex == 0, sp, shading_scratch(0));
    const Material& material = *sp.material;
    ++counters.shading;
    if (path.spectral_active && (material.has_spectral || material.emission_spectral.spectral())) ++counters.spectral_shading;
    add_surface_emission(path, sp);
    if (path.bounces.terminate_on_next_surface) break;
    if (path.bounces.terminate_after_next_hit) {
      // Past a bounce cap the path still goes on through transparent surfaces (Cycles'
      // PATH_RAY_TERMINATE_AFTER_TRANSPARENT) for the emission behind them.
      if (!pass_through(path, sp, true, ray)) break;
      trace_on(ray, hit, hit_distance);
      continue;
    }

    // Russian roulette (Cycles 3.4: after the emission, before direct light).
    path.rr_scale = 1.0f;
    const float survive = continuation_probability(path.vertex, path.proxy, limits);
    if (survive < 1.0f) {
      if (!(survive > 0.0f) || samples.get_1d(path.vertex, PathDimension::RussianRoulette) >= survive) break;
      path.proxy = path.proxy / survive;
      if (path.recording) {
        path.rr_scale = 1.0f / survive;
      } else {
        path.beta = path.beta / survive;
        path.grey /= survive;
        path.light_passes.divide_throughputs(survive);
      }
    }

    if (pass_through(path, sp, false, ray)) {
      trace_on(ray, hit, hit_distance);
      continue;
    }

    // A material without a program keeps its id (a per-hit copy keeps its original's, which has
    // no constant lobes).
    const std::optional<Bsdf>* lobes =
        material.id >= 0 && size_t(material.id) < constant_lobes_.size() ? &constant_lobes_[size_t(material.id)] : nullptr;
    Bsdf bsdf = lobes && *lobes ? bsdf_from_constant_lobes(**lobes, sp, path.ctx) : bsdf_at(material, sp, path.ctx);
    const bool first_passes = path.light_passes.active() && path.vertex == 0;
    if (first_passes) path.light_passes.add_primary(path, sp, bsdf, lobes && *lobes ? &primary_lobes_[size_t(material.id)] : nullptr);
    if (bsdf.empty()) {
      // Before an emission-only surface ends the path: Cycles writes its AO too.
      if (first_passes) path.light_passes.ambient_occlusion(path, scene_, settings_.passes.ao_distance, sp, nullptr, false);
      break;
    }
    if (!path.recording && bsdf.has_spectral() && path.spectral_active) {
      // The first spectral vertex: from here on the path is recorded and folded back.
      path.recording = true;
      path.record_beta = path.beta;
      path.record_grey = path.grey;
      if (path.light_passes.active()) path.light_passes.start_recording(path);
      path.push_record();
    }

    if (bsdf.has_non_delta() && !lights_.empty()) next_event(path, sp, bsdf, path.ctx);

    // Continue the path by sampling the BSDF.
    BsdfValue f;
    BsdfSample bs;
    const int k = path.vertex;
    const bool split = path.light_passes.split_by_kind() && k == 0;  // the light passes split the first event by kind
    BsdfValue f_kind[kLobeKindCount];
    // A one-lobe, one-component BSDF reads no lobe or component number: not drawn (~50 instructions).
    const bool one_event = bsdf.samples_one_event();
    const float u_lobe = one_event ? 0.0f : samples.get_1d(k, PathDimension::BsdfLobe);
    const float u_component = one_event ? 0.0f : samples.get_1d(k, PathDimension::BsdfComponent);
    const bool sampled = bsdf.sample(sp.wo, u_lobe, u_component, samples.get(k, PathDimension::BsdfDirection), path.ctx, bs, f,
                                     split ? f_kind : nullptr);
    if (first_passes) path.light_passes.ambient_occlusion(path, scene_, settings_.passes.ao_distance, sp, &bs, sampled);
    if (!sampled) break;
    // A grey lobe passes both parts of the light it gathers unchanged along a delta event (a
    // mirror or clear glass: an iridescent reflection stays spectral). Along a non-delta event (a
    // grey diffuse or neutral highlight) it gathers as an RGB lobe does: exact for the pixel
    // (RGB is linear), and spectral work stays where spectral light is seen directly or through
    // specular chains.
    const float inv_pdf = path.rr_scale / bs.pdf;
    const bool pass_grey = bs.delta();
    const Rgb factor_rgb = (pass_grey ? f.rgb : f.rgb + Rgb(f.grey)) * inv_pdf;
    const float factor_grey = pass_grey ? f.grey * inv_pdf : 0.0f;
    if (k == 0 && path.light_passes.split()) {
      path.light_passes.set_first_factors(path, split ? f_kind : nullptr, factor_rgb, factor_grey, pass_grey, inv_pdf);
    } else if (!path.recording) {
      path.light_passes.scale_throughputs(factor_rgb + Rgb(factor_grey), factor_grey);
    }
    if (path.recording) {
      PathFactor& T = path.record().factor;
      T.rgb = factor_rgb;
      T.grey = factor_grey;
      Rgb spectral_proxy;
      if (f.has_spectral) {
        f.scale(inv_pdf);
        path.spectral.coefficients_from_values(f.spectral, T.spectral);
        // The factor's RGB response to white light, for the throughput estimate.
        SampledSpectrum response;
        path.spectral.basis().add_product(response, path.spectral.smooth_white(), T.spectral, 1.0f);
        spectral_proxy = path.spectral.rgb_from_spectral(response);
      }
      path.proxy = path.proxy * (factor_rgb + Rgb(factor_grey) + spectral_proxy);
    } else {
      path.beta = path.beta * (factor_rgb + Rgb(factor_grey));
      path.grey *= factor_grey;
      path.proxy = path.beta;
    }
    path.bounces.next(bs.flags, limits);
    path.prev_delta = bs.delta();
    path.specular_chain = path.specular_chain && path.prev_delta;
    path.prev_pdf = bs.pdf;
    path.prev_p = sp.p;
    path.pass_distance = 0.0f;
    ++path.vertex;

    ray = {sp.offset_origin(bs.wi), bs.wi, 0.0f, 1e30f, path.time};
    trace_on(ray, hit, hit_distance);
    if (first_passes) path.light_passes.ambient_occlusion_along(hit_distance, settings_.passes.ao_distance);
  }

  if (path.recording) {
    PathRadiance L;
    // With light passes the accounting folds the records: their shares come out of the same fold.
    Radiance* pass = nullptr;  // a light pass that takes the pixel's increment of L
    if (path.light_passes.active()) pass = path.light_passes.fold_recorded(path, L);
    else path.fold.fold_back(path.records->data(), path.n_records, L);
    if (pass) path.fold.add_through_prefix(L, path.record_beta, path.record_grey, path.pixel, *pass);
    else path.fold.add_through_prefix(L, path.record_beta, path.record_grey, path.pixel);
  }
  return path.pixel;
}

}  // namespace morpho
