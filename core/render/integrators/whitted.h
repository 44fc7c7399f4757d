// The paper's tracer (Dong et al. 2006; Table 1): Whitted-style direct light with shadow rays
// from every light (soft shadows by sampling lights with a size), light from the world, and
// perfect specular reflection and refraction followed to a maximum depth. Kept as the
// "whitted" integrator; the path integrator (path.h) is the default.
//
// At every interaction each lobe takes the form of the light it needs: an RGB lobe uses the
// lights' RGB form and converts a gathered spectral part to RGB; a spectral lobe uses the lights'
// spectral form and converts a gathered RGB part to a spectrum (Jakob-Hanika per conversion); a
// grey lobe scales both parts as they are. The same code runs every render mode.
#pragma once

#include "render/bsdf/bsdf.h"
#include "render/integrators/integrator_types.h"
#include "render/render_settings.h"
#include "render/scene.h"
#include "render/spectral_scene.h"

namespace morpho {

class WhittedIntegrator {
 public:
  // spectral may be null when the scene has no films and the render does no spectral work.
  WhittedIntegrator(const Scene& scene, const RenderSettings& settings, const SpectralScene* spectral);

  Radiance shade_primary(const Ray& ray, const Hit& hit, const SampleStream& samples, SpectralSample& spectral,
                         RayCounters& counters, float& coverage) const;

 private:
  struct Context;  // per call: samples, spectral sample, counters, shading context

  // `spectral_caller`: every factor the caller puts on this ray's radiance is spectral (a
  // mirror-like film or spectral mirror), so the world it sees arrives in its precomputed
  // spectral form, as direct light does at spectral elements, instead of as RGB converted there.
  Radiance trace(const Ray& ray, int depth, Context& ctx, bool spectral_caller = false) const;
  Radiance shade(const Ray& ray, const Hit& hit, int depth, Context& ctx) const;
  Radiance miss(const Ray& ray, int depth, Context& ctx, bool spectral_caller = false) const;
  // The world's RGB radiance along a ray: its node program per direction, or its constant colour.
  Rgb world_rgb(const Ray& ray, bool camera_ray) const;
  void direct_light(const SurfacePoint& sp, const Bsdf& bsdf, int depth, Context& ctx, Radiance& L) const;
  void specular(const SurfacePoint& sp, const Bsdf& bsdf, int depth, Context& ctx, Radiance& L) const;

  const Scene& scene_;
  RenderSettings settings_;
  const SpectralScene* spectral_scene_;
  Rgb world_rgb_;
  const ShaderProgram* world_program_ = nullptr;
  bool transparent_scene_ = false;  // some material lets light through (shadow rays cross surfaces)
  bool world_spectral_ = false;  // the world's radiance goes into the spectral part
};

}  // namespace morpho
