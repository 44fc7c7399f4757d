// The integrator a render uses, chosen by RenderSettings::integrator: the path tracer
// (integrators/path.h, the default) or the paper's Whitted tracer (integrators/whitted.h). Both
// carry the hybrid colour of Dong et al. 2006; the renderer only calls shade_primary().
#pragma once

#include <memory>

#include "render/integrators/integrator_types.h"
#include "render/integrators/path.h"
#include "render/integrators/whitted.h"

namespace morpho {

class Integrator {
 public:
  // spectral may be null when the render does no spectral work and reduces no films.
  Integrator(const Scene& scene, const RenderSettings& settings, const SpectralScene* spectral);
  ~Integrator();

  // Shades a primary hit found by the packet tracer; `hit` may be invalid (a miss). coverage is
  // 1 for a hit, 0 for a miss.
  // passes: the sample's light passes (render/pass_contributions.h), or null; only the path
  // integrator fills them (the renderer drops light passes under the Whitted one).
  Radiance shade_primary(const Ray& ray, const Hit& hit, const SampleStream& samples, SpectralSample& spectral,
                         RayCounters& counters, float& coverage, PassContributions* passes = nullptr) const {
    return path_ ? path_->shade_primary(ray, hit, samples, spectral, counters, coverage, passes)
                 : whitted_->shade_primary(ray, hit, samples, spectral, counters, coverage);
  }
  // Null for the Whitted integrator.
  const PathIntegrator* path() const { return path_.get(); }
  // PathIntegrator::constant_camera_miss, null for the Whitted integrator.
  const Radiance* constant_camera_miss() const { return path_ ? path_->constant_camera_miss() : nullptr; }
  bool camera_miss_files_environment() const { return path_ && path_->camera_miss_files_environment(); }

 private:
  std::unique_ptr<PathIntegrator> path_;
  std::unique_ptr<WhittedIntegrator> whitted_;
};

}  // namespace morpho
