#include "render/bsdf/dispersive_dielectric.h"

#include <algorithm>

#include "optics/fresnel.h"
#include "render/bsdf/microfacet.h"

namespace morpho {

void DispersiveDielectricLobe::fresnel(Vec3 wo, ShadingContext& ctx, float* eta, float* reflectance) const {
  const std::span<const float> lambda = ctx.wavelengths();
  for (int i = 0; i < ctx.n(); ++i) {
    const float ni = float(index->at(lambda[size_t(i)]).real());
    eta[i] = entering ? ni : 1.0f / ni;
    reflectance[i] = fresnel_dielectric(wo.z, eta[i]);
  }
}

bool DispersiveDielectricLobe::sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s,
                                      BsdfValue& f_cos) const {
  const int n = ctx.n();
  if (wo.z <= 0.0f || n == 0) return false;
  float eta[kMaxSpectralSamples], fr[kMaxSpectralSamples];
  fresnel(wo, ctx, eta, fr);
  float mean_fr = 0.0f;
  for (int i = 0; i < n; ++i) mean_fr += fr[i];
  mean_fr /= float(n);
  if (uc < mean_fr) {
    s.wi = Vec3(-wo.x, -wo.y, wo.z);
    s.pdf = mean_fr;
    s.flags = kLobeReflection | kLobeSpecular;
    f_cos.add_spectral(fr, transmission.scale, n);
    return true;
  }
  const int j = std::min(n - 1, int(u.x * float(n)));
  if (fr[j] >= 1.0f || !refract(wo, Vec3(0.0f, 0.0f, 1.0f), eta[j], s.wi)) return false;
  s.pdf = 1.0f - mean_fr;
  s.flags = kLobeTransmission | kLobeSpecular;
  const float tint_j = transmission.domain == LobeDomain::Spectral && transmission.values ? transmission.values[j] : transmission.rgb.g;
  float single[kMaxSpectralSamples];
  std::fill_n(single, n, 0.0f);
  single[j] = (1.0f - fr[j]) * tint_j * float(n);
  f_cos.add_spectral(single, transmission.scale, n);
  return s.pdf > 0.0f;
}

}  // namespace morpho
