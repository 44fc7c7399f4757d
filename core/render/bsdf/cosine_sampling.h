// Cosine-weighted hemisphere sampling shared by the diffuse-type lobes (Lambert, Burley's
// diffuse, sheen, translucent: Cycles samples all of them so, sample_cos_hemisphere): wi about
// +Z (reflection) or -Z (transmission), pdf = |cos theta_i| / pi.
#pragma once

#include "render/bsdf/lobe.h"
#include "render/bsdf/shading_context.h"
#include "render/sampling.h"

namespace morpho {

inline float cosine_lobe_pdf(Vec3 wo, Vec3 wi, bool transmission) {
  if (wo.z <= 0.0f) return 0.0f;
  const float c = transmission ? -wi.z : wi.z;
  return c > 0.0f ? c * kInvPi : 0.0f;
}

// Samples wi for `lobe` (which must have flags() and eval()) and evaluates it there.
template <class L>
bool sample_cosine_lobe(const L& lobe, Vec3 wo, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) {
  if (wo.z <= 0.0f) return false;
  const bool transmission = (lobe.flags() & kLobeTransmission) != 0;
  s.wi = sample_cosine_hemisphere(u);
  if (transmission) s.wi.z = -s.wi.z;
  s.pdf = cosine_lobe_pdf(wo, s.wi, transmission);
  s.flags = lobe.flags();
  if (!(s.pdf > 0.0f)) return false;
  lobe.eval(wo, s.wi, ctx, f_cos);
  return true;
}

}  // namespace morpho
