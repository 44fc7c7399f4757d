#include "render/integrator.h"

namespace morpho {

Integrator::Integrator(const Scene& scene, const RenderSettings& settings, const SpectralScene* spectral) {
  if (settings.integrator == IntegratorKind::Whitted) whitted_ = std::make_unique<WhittedIntegrator>(scene, settings, spectral);
  else path_ = std::make_unique<PathIntegrator>(scene, settings, spectral);
}

Integrator::~Integrator() = default;

}  // namespace morpho
