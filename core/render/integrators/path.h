// Unidirectional path tracing with next-event estimation at every non-delta vertex and multiple
// importance sampling against BSDF sampling (Veach 1997, power heuristic), for every lamp kind,
// the world and emissive meshes (lights/scene_lights.h); Russian roulette and bounce caps as
// Cycles 3.4 (integrators/bounce_limits.h); per-contribution clamps as Cycles' film_clamp_light.
// The path loop reads like pbrt-v4's PathIntegrator::Li. The hybrid colour along the path:
// integrators/hybrid_path.h.
#pragma once

#include <optional>
#include <vector>

#include "render/bsdf/bsdf.h"
#include "render/integrators/hybrid_path.h"
#include "render/integrators/integrator_types.h"
#include "render/integrators/light_pass_accounting.h"
#include "render/lights/scene_lights.h"
#include "render/pass_contributions.h"
#include "render/render_settings.h"
#include "render/scene.h"
#include "render/spectral_scene.h"

namespace morpho {

struct PathState;  // integrators/path_state.h

class PathIntegrator {
 public:
  // spectral may be null when the render does no spectral work and reduces no films.
  PathIntegrator(const Scene& scene, const RenderSettings& settings, const SpectralScene* spectral);

  // The radiance of one camera sample whose first hit (or miss) is `hit`; coverage is 1 for a hit.
  // passes (may be null): the sample's light passes, filled as pass_contributions.h defines them.
  Radiance shade_primary(const Ray& ray, const Hit& hit, const SampleStream& samples, SpectralSample& spectral,
                         RayCounters& counters, float& coverage, PassContributions* passes = nullptr) const;

  const SceneLights& lights() const { return lights_; }
  // The radiance shade_primary returns for every camera ray that escapes when no light pass is
  // filled, where that is one value for the whole render (a constant world, fixed wavelengths,
  // no lamp the camera can see); null otherwise. The tile loop adds it to the film without a
  // call per sky sample (most of Fig. 2a's camera samples).
  const Radiance* constant_camera_miss() const {
    return constant_camera_miss_ && !camera_sees_lamps_ ? &*constant_camera_miss_ : nullptr;
  }
  // Whether such a sky sample files its light in the Environment pass (the world seen by the
  // camera ray, nothing with Film > Transparent or a black world): that pass's value is then
  // the sample's radiance itself (add_miss adds it through the camera's prefix 1, as to the pixel).
  bool camera_miss_files_environment() const { return !settings_.transparent && !world_rgb_.is_black(); }

 private:
  using Path = PathState;  // the state of one camera sample's path
  using CameraSeen = LightPassAccounting::CameraSeen;

  // Light reaching the path's current vertex along its ray: lamps in front of the surface, the
  // world and suns where it escapes, the surface's own emission; MIS-weighted against the light
  // sampler unless the previous vertex was the camera or a delta lobe.
  void add_lamp_hits(Path& path, const Ray& ray, float t_max) const;
  // One lamp the segment hit (the rare case, out of line).
  [[gnu::noinline]] void add_lamp_hit(Path& path, const Ray& ray, uint32_t lamp, const LampSample& hit) const;
  void add_miss(Path& path, const Ray& ray) const;
  void add_surface_emission(Path& path, const SurfacePoint& sp) const;
  // Next-event estimation from a non-delta vertex: one light from the sampler, MIS-weighted.
  void next_event(Path& path, const SurfacePoint& sp, const Bsdf& bsdf, ShadingContext& ctx) const;
  // The light of a source with both forms, times scale, into C (the grey-factor route).
  // ray: the ray that reached the light (the world's program reads its direction).
  void add_source_light(Path& path, PathRadiance& C, LightKind kind, uint32_t index, const Material* material,
                        const Ray& ray, float scale) const;
  // The world's light towards ray.direction into C (spectral_form: with its spectral form).
  void add_world_light(SpectralSample& spectral, bool spectral_form, const Ray& ray, bool camera_ray, PathRadiance& C,
                       float scale) const;
  // A camera sample whose ray escapes, when no light pass is filled and no lamp shows to the
  // camera: the world alone, as the path loop computes it, without building the path's state
  // (most of Fig. 2a's camera samples see only the sky).
  Radiance shade_camera_miss(const Ray& camera_ray, SpectralSample& spectral) const;
  Radiance camera_miss(const Ray& camera_ray, SpectralSample& spectral) const;  // computed, never the constant
  // A sampled light's RGB form, and its spectral form (what an RGB / a spectral lobe takes).
  // p: the shading point the light was sampled from.
  Rgb source_rgb(Vec3 p, const LightChoice& light) const;
  void add_source_spectrum(Path& path, Vec3 p, const LightChoice& light, SampledSpectrum& out) const;
  // The world's RGB radiance towards a direction (its program, or its constant colour).
  Rgb world_rgb(Vec3 origin, Vec3 direction, bool camera_ray) const;
  // What a shadow ray keeps: 1 or 0 (occluded), or a transparency product (transparent scenes).
  Rgb shadow_transmittance(Path& path, const Ray& shadow) const;
  // Transparency at a hit: pass straight through (true: `ray` continues beyond sp, the throughput
  // takes the transparency) or scatter there (false; the throughput takes 1 / (1 - p_pass)).
  bool pass_through(Path& path, const SurfacePoint& sp, bool must_pass, Ray& ray) const;
  // Contribution C of the current vertex: clamped, then into the pixel or the vertex record, and
  // into the light passes (integrators/light_pass_accounting.h; by_kind: next-event estimation
  // at the camera's hit split by lobe kind).
  void add_contribution(Path& path, PathRadiance& C, int clamp_bounce, CameraSeen seen = CameraSeen::Emission,
                        PathRadiance* by_kind = nullptr) const;
  // Cycles' film_clamp_light on C (clamp_bounce > 0: the indirect clamp): the sum of the
  // estimate proxy * RGB(C) at most 3 * clamp. Returns the scale applied (1: none).
  float clamp_contribution(Rgb proxy, const HybridFold& fold, PathRadiance& C, int clamp_bounce) const;

  const Scene& scene_;
  RenderSettings settings_;
  const SpectralScene* spectral_scene_;
  SceneLights lights_;
  Rgb world_rgb_;
  const ShaderProgram* world_program_ = nullptr;  // a world node tree, evaluated per direction
  bool world_spectral_source_ = false;        // the world shows in the spectral part
  std::vector<uint8_t> lamp_spectral_source_;  // per lamp
  std::vector<uint32_t> hittable_lamps_;       // lamps with a size and power
  bool camera_sees_lamps_ = false;             // some hittable lamp is visible to the camera
  std::vector<Rgb> spectral_emission_rgb_;    // per material id: RGB form of its spectral emission
  // Per material id: its lobes where they are the same at every hit (bsdf_at.h has_constant_lobes),
  // made once here; the path loop then copies them instead of running bsdf_at per hit.
  std::vector<std::optional<Bsdf>> constant_lobes_;
  // Per material with constant lobes: the light passes' kinds and colours of its camera hits.
  std::vector<PrimaryLobes> primary_lobes_;
  bool spectral_mode_ = false;
  bool transparent_scene_ = false;  // some material lets light through (shadow rays cross surfaces)
  // shade_camera_miss's result where it is the same for every camera sample (a constant world,
  // fixed wavelengths); empty otherwise.
  std::optional<Radiance> constant_camera_miss_;
};

}  // namespace morpho
