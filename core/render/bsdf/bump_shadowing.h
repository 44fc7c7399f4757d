// The bump terminator term Cycles 3.4 puts on diffuse closures whose normal a Normal Map or Bump
// bent off the smooth shading normal (kernel/closure/bsdf.h, bump_shadowing_term; Chiang, Li and
// Burley 2019, "Taming the Shadow Terminator"):
//   g = (Ns.wi) / ((N.wi) (Ns.N)),  term = 1 for g >= 1, 0 for g < 0, else -g^3 + g^2 + g,
// Ns the smooth normal (negated for transmission), N the bent one, wi towards the light. Without it
// a bent normal lights the dark side of the terminator at full strength.
#pragma once

#include "base/math.h"

namespace morpho {

inline float bump_shadowing_term(Vec3 smooth, Vec3 bent, Vec3 wi) {
  const float denom = dot(bent, wi) * dot(smooth, bent);
  const float g = denom != 0.0f ? dot(smooth, wi) / denom : 0.0f;  // Cycles' safe_divide
  if (g >= 1.0f) return 1.0f;
  if (!(g >= 0.0f)) return 0.0f;
  const float g2 = g * g;
  return -g2 * g + g2 + g;
}

}  // namespace morpho
