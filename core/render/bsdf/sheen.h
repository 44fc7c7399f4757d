// The Principled BSDF's sheen (Burley 2012, B.1: f_sheen = sheen * C_sheen * (1 - wi.h)^5), as
// Cycles 3.4 evaluates it (kernel/closure/bsdf_principled_sheen.h):
//   f cos_i = tint * (1 - wi.h)^5 * cos_i  (no 1/pi: Burley's form),
// h the bisector of wi and wo; a grazing rim on cloth-like surfaces. Sampled by the cosine-
// weighted hemisphere, as Cycles; its sample weight is Cycles' avg_value (1 - cos_o)^5 cos_o
// times the tint. The tint (sheen * lerp(1, base / luminance(base), sheen tint) * the diffuse
// weight) is computed by the add-on / the principled_v1 operation.
#pragma once

#include "render/bsdf/lobe.h"
#include "render/bsdf/principled_diffuse.h"
#include "render/bsdf/shading_context.h"

namespace morpho {

struct SheenLobe {
  LobeTint tint;

  static constexpr uint8_t kFlags = kLobeReflection | kLobeDiffuse;
  uint8_t flags() const { return kFlags; }
  LobeDomain domain() const { return tint.domain; }
  float shape(Vec3 wo, Vec3 wi) const;  // f cos_i / tint
  void eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  bool sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const;
  float sample_weight(Vec3 wo, ShadingContext& ctx) const {
    return tint.average() * schlick_weight(wo.z) * std::max(wo.z, 0.0f);
  }
};

}  // namespace morpho
