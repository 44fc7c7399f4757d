// Normal-dependent nodes (op_normal.cpp).
#pragma once

#include "base/math.h"

namespace morpho {

// Cycles' ensure_valid_reflection (kernel/closure/bsdf_util.h): tilts a shading normal N
// towards Ng just enough that the reflection of I about it stays above the surface.
Vec3 ensure_valid_reflection(Vec3 ng, Vec3 i, Vec3 n);

}  // namespace morpho
