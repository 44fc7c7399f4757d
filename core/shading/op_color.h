// Colour nodes (op_color.cpp).
#pragma once

#include "base/math.h"

namespace morpho {

// Blender's Mix node in colour mode (MixRGB): `mode` indexes MIX, DARKEN, ... VALUE; t is the
// factor as given (clamping is the caller's choice, as in the node).
Vec3 shader_mix(int mode, float t, Vec3 c1, Vec3 c2);

}  // namespace morpho
