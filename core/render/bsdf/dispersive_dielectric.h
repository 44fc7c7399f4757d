// A smooth dispersive dielectric (the spectral_dielectric element): n depends on the wavelength.
// Reflection is spectral (the Fresnel term per evaluation wavelength). The refracted direction
// depends on the wavelength, so transmission continues for one evaluation wavelength j picked
// uniformly, weighted by their count n so the estimator stays unbiased: the transmitted factor is
// n (1 - F_j) tint_j at wavelength j and 0 elsewhere (docs/ARCHITECTURE.md, "Dispersion").
#pragma once

#include "optics/refractive_index.h"
#include "render/bsdf/lobe.h"
#include "render/bsdf/shading_context.h"

namespace morpho {

struct DispersiveDielectricLobe {
  LobeTint transmission;  // spectral or grey; its scale weights both events
  const RefractiveIndex* index = nullptr;
  bool entering = true;  // wo is outside (n_transmitted = n(lambda))

  static constexpr uint8_t kFlags = kLobeReflection | kLobeTransmission | kLobeSpecular;
  uint8_t flags() const { return kFlags; }
  LobeDomain domain() const { return LobeDomain::Spectral; }
  void eval(Vec3, Vec3, ShadingContext&, BsdfValue&) const {}
  float pdf(Vec3, Vec3) const { return 0.0f; }
  // uc chooses reflection (probability: the mean Fresnel reflectance) or refraction; u.x picks the
  // refracted wavelength.
  bool sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const;
  float sample_weight(Vec3 wo, ShadingContext& ctx) const { return transmission.scale; }

  // eta_i = n_t / n_i at each evaluation wavelength, and the Fresnel reflectance there.
  void fresnel(Vec3 wo, ShadingContext& ctx, float* eta, float* reflectance) const;
};

}  // namespace morpho
