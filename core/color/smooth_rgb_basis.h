// A linear RGB -> spectrum map for sums of light (the path integrator's conversion of gathered
// RGB light at a spectral element, docs/ARCHITECTURE.md): U(rgb) = r S_r + g S_g + b S_b with
// S_c = D65n * rho_c, D65n the spectrum of linear-sRGB white (D65 / Y_D65) and rho_r + rho_g +
// rho_b = 1 the smoothest non-negative partition of unity with RGB(S_c) = e_c exactly
// (tools/smooth_rgb_basis.py solves the quadratic programme; core/data/smooth_rgb_basis.csv).
// So U is linear (a converted sum is the sum of the conversions: unbiased on stochastic sums),
// RGB(U(rgb)) = rgb, U(1, 1, 1) = D65n (near-white light keeps the white's spectrum), and U(rgb)
// is non-negative for non-negative rgb.
#pragma once

#include "base/rgb.h"
#include "color/spectrum_dense.h"

namespace morpho {

// S_c for channel c = 0 (red), 1 (green), 2 (blue), in the radiometric convention; parsed once.
const DenseSpectrum& smooth_rgb_basis(int channel);
// U(rgb) as a dense spectrum.
DenseSpectrum spectrum_from_linear_srgb_smooth(Rgb rgb);

}  // namespace morpho
