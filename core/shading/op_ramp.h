// Table lookups of Color Ramp and curves (op_ramp.cpp).
#pragma once

namespace morpho {

// Cycles' rgb_ramp_lookup / float_ramp_lookup over `n` entries of `width` floats at f in [0, 1]
// (clamped; with `extrapolate`, linear beyond the ends from the last two entries).
void ramp_lookup(const float* table, int width, int n, float f, bool interpolate, bool extrapolate, float* out);

}  // namespace morpho
