// The Principled BSDF's clearcoat as Cycles 3.4 evaluates it (svm_closure.h and
// bsdf_microfacet.h, CLOSURE_BSDF_MICROFACET_GGX_CLEARCOAT_ID; Burley 2012, B.2):
//   f cos_i = weight * F(wi.h) D_GTR1(h) G1(wo) G1(wi) / (4 cos_o),
//   D_GTR1 = (a^2 - 1) / (pi ln(a^2) (1 + (a^2 - 1) cos^2 theta_h)), a = clearcoat roughness^2,
//   G1 the separable Smith GGX term at a fixed alpha 0.25 (Burley's choice, Cycles' alpha2 = 0.0625),
//   F the dielectric Fresnel at IOR 1.5 (Cycles' interpolate_fresnel_color with F0 = cspec0 = 0.04
//   is exactly that), weight = the closure weight (the mix weight) x 0.25 * clearcoat (grey: it
//   passes both parts of the hybrid colour).
// Sampled from D_GTR1 cos theta_h (Burley 2012, B.2 eq. 5: cos^2 theta_h = (1 - a^2^(1 - u)) /
// (1 - a^2)), pdf = D cos_h / (4 wo.h). Cycles 3.4 samples GGX visible normals and reports the
// GTR1 density instead (a mismatch); here sampling and pdf agree, so the estimate is unbiased.
// A Clearcoat Normal (Cycles: bsdf->N = clearcoat_normal) tilts the coat's frame: directions of
// the shading frame are taken to the coat's own (Frame::from_normal of the coat normal there).
#pragma once

#include "render/bsdf/lobe.h"
#include "render/bsdf/shading_context.h"

namespace morpho {

inline constexpr float kClearcoatMaskingAlpha = 0.25f;
inline constexpr float kClearcoatIor = 1.5f;
// The lobe's weight is this times Clearcoat (Cycles: fresnel_color *= 0.25 * clearcoat).
inline constexpr float kClearcoatWeightScale = 0.25f;
// Cycles' CLOSURE_WEIGHT_CUTOFF: a Clearcoat at or below it makes no coat closure.
inline constexpr float kClearcoatCutoff = 1e-5f;

// Generalised Trowbridge-Reitz with gamma = 1 (Burley 2012, B.2 eq. 4); alpha in (0, 1).
inline float gtr1_d(float cos_h, float alpha) {
  const float a2 = alpha * alpha;
  return (a2 - 1.0f) / (kPi * std::log(a2) * (1.0f + (a2 - 1.0f) * cos_h * cos_h));
}

struct ClearcoatLobe {
  LobeTint weight;        // closure weight x coat: what the lobe reflects, grey
  float alpha = 0.0009f;  // clearcoat roughness^2, clamped to [1e-4, 0.999] (GTR1 needs a != 1)
  float coat = 1.0f;      // 0.25 * Clearcoat (Cycles' extra->clearcoat factor): weight / coat is
                          // the closure weight, the coat's Glossy Color
  bool tilted = false;    // the coat has its own normal: `normal`, in the shading frame (z > 0)
  Vec3 normal{0.0f, 0.0f, 1.0f};

  static constexpr uint8_t kFlags = kLobeReflection | kLobeGlossy;
  uint8_t flags() const { return kFlags; }
  LobeDomain domain() const { return weight.domain; }
  float shape(Vec3 wo, Vec3 wi) const;  // f cos_i / weight, in the coat's frame
  void eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  bool sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const;
  float sample_weight(Vec3 wo, ShadingContext& ctx) const;
};

}  // namespace morpho
