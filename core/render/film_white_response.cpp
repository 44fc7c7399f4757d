#include "render/film_white_response.h"

#include "color/colorimetry.h"

namespace morpho {

Rgb rgb_of_white_response(const SpectralBasis& basis, const SampledSpectrum& white, const float* values) {
  SampledSpectrum lobe, response;
  basis.reflectance_from_values(values, lobe);
  basis.add_product(response, white, lobe, 1.0f);
  return linear_srgb_from_xyz(basis.xyz(response, nullptr));
}

FilmWhiteResponseTable::FilmWhiteResponseTable(const FilmCosineTable& table, const SpectralBasis& basis,
                                               const SampledSpectrum& white)
    : intervals_(table.intervals()) {
  rows_.reserve(size_t(intervals_) + 1);
  for (int i = 0; i <= intervals_; ++i) rows_.push_back(rgb_of_white_response(basis, white, table.row(i)));
}

}  // namespace morpho
