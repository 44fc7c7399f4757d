// A film's colour as the Glossy Color pass takes it, tabulated against cos(theta): the linear sRGB
// of its reflectance's response to the smooth white (what LightPassAccounting::add_primary makes
// of a spectral lobe's colour: coefficients, times S_r + S_g + S_b, to XYZ, to RGB), at each node
// of the film's cosine table (optics/thin_film_cosine_table.h), read by linear interpolation.
//
// The chain is linear in R (a copy, a product with a fixed spectrum, a fixed weighted sum, a 3x3
// matrix) and the cosine table interpolates R linearly between the same nodes, so the chain of
// the interpolated R and the interpolation of the nodes' chains are one value in exact arithmetic:
// the table changes only float rounding (bounded in film_white_response_test.cpp), and a camera
// hit on a film pays one RGB interpolation instead of 16 bins through the chain. Sampled bases
// only: Composite's XYZ clamps (not linear), Hero's wavelengths change per sample (no table).
#pragma once

#include <algorithm>
#include <vector>

#include "base/rgb.h"
#include "color/spectrum_sampled.h"
#include "optics/thin_film_cosine_table.h"
#include "render/spectral_basis.h"

namespace morpho {

// The chain for one reflectance's values at the basis's evaluation wavelengths, as add_primary
// applies it to a spectral lobe's colour.
Rgb rgb_of_white_response(const SpectralBasis& basis, const SampledSpectrum& white, const float* values);

class FilmWhiteResponseTable {
 public:
  // table: a valid cosine table at basis's evaluation wavelengths; white: S_r + S_g + S_b.
  FilmWhiteResponseTable(const FilmCosineTable& table, const SpectralBasis& basis, const SampledSpectrum& white);

  // rgb_of_white_response of the table's R at cos_theta (the same clamp of cos and the same
  // interval and weight as FilmCosineTable::reflectance).
  Rgb at(float cos_theta) const {
    const float c = cos_theta > 0.0f ? std::min(cos_theta, 1.0f) : 0.0f;
    const float x = c * float(intervals_);
    const int i = std::min(int(x), intervals_ - 1);
    const float t = x - float(i);
    const Rgb a = rows_[size_t(i)], b = rows_[size_t(i) + 1];
    return a + (b - a) * t;
  }

 private:
  int intervals_ = 0;
  std::vector<Rgb> rows_;  // intervals_ + 1 nodes, node i at cos = i / intervals_
};

}  // namespace morpho
