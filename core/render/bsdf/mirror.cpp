#include "render/bsdf/mirror.h"

namespace morpho {

bool MirrorLobe::sample(Vec3 wo, float uc, Vec2 u, ShadingContext& ctx, LobeSample& s, BsdfValue& f_cos) const {
  if (wo.z <= 0.0f) return false;
  s.wi = Vec3(-wo.x, -wo.y, wo.z);
  s.pdf = 1.0f;
  s.flags = kFlags;
  reflectance(wo, f_cos);
  return true;
}

}  // namespace morpho
