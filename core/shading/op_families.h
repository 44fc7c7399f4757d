// The operation families the shader VM's table is made of (op_table.cpp); one file each.
#pragma once

#include <span>

#include "shading/program.h"

namespace morpho {

std::span<const OpDef* const> math_ops();      // op_math.cpp
std::span<const OpDef* const> color_ops();     // op_color.cpp
std::span<const OpDef* const> ramp_ops();      // op_ramp.cpp
std::span<const OpDef* const> texture_ops();   // op_texture.cpp
std::span<const OpDef* const> geometry_ops();  // op_geometry.cpp
std::span<const OpDef* const> normal_ops();    // op_normal.cpp
std::span<const OpDef* const> image_ops();     // op_image.cpp
std::span<const OpDef* const> bsdf_input_ops();  // op_bsdf_inputs.cpp

}  // namespace morpho
