// Colour functions of Blender's nodes, as Cycles defines them (util/color.h, svm/math_util.h,
// svm/wavelength.h): HSV and HSL round trips, the sRGB transfer function, the blackbody fit and
// the wavelength colour.
#pragma once

#include "base/math.h"

namespace morpho::svm {

Vec3 rgb_to_hsv(Vec3 rgb);
Vec3 hsv_to_rgb(Vec3 hsv);
Vec3 rgb_to_hsl(Vec3 rgb);
Vec3 hsl_to_rgb(Vec3 hsl);

float srgb_to_linear(float c);
// Blender's Filmic Log colour space -> scene linear (its config.ocio to_reference: the inverse
// lg2 allocation over [-12.473931188, 4.026068812] stops).
float filmic_log_to_linear(float c);

// Linear Rec.709 colour of a blackbody at `kelvin` (Cycles' svm_math_blackbody_color_rec709: a
// piecewise rational fit, 800 K .. 12000 K), clamped to non-negative as the node does.
Vec3 blackbody_rgb(float kelvin);
// Blender's Wavelength node: CIE 1931 at 5 nm steps (380 .. 780 nm) to linear Rec.709,
// scaled by 1 / 2.52 and clamped to non-negative.
Vec3 wavelength_rgb(float wavelength_nm);

}  // namespace morpho::svm
