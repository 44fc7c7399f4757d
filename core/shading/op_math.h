// Math, Vector Math, Clamp, Map Range and socket conversions (op_math.cpp).
#pragma once

#include "base/math.h"

namespace morpho {

// Blender's Math node: `mode` indexes the op's modes (ADD, SUBTRACT, ... DEGREES).
float shader_math(int mode, float a, float b, float c);
// Blender's Vector Math node; scalar results (dot, distance, length) go to `value`.
Vec3 shader_vector_math(int mode, Vec3 a, Vec3 b, Vec3 c, float scale, float& value);

}  // namespace morpho
