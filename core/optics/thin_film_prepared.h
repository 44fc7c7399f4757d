// The render-time form of a thin film: a ThinFilm evaluated once at a fixed wavelength list
// (e.g. the renderer's spectral grid), so that a shading sample only pays for the wave optics.
//
//   PreparedThinFilm film(thin_film_preset("gold_300nm_on_copper"), grid);  // per material
//   film.reflectance(cos_theta, spectrum);                                   // per shading sample
//
// With samples_per_bin = K > 1 each output value is the mean of K stratified wavelengths in its
// bin (a box filter): thick films (optical thickness > ~2 um) oscillate faster in lambda than a
// coarse grid samples, and point samples alias into false colour bands (docs/THIN_FILM.md).
//
// The indices, 1/n^2 and 4 pi d / lambda are stored in blocks of kLanes wavelengths (structure
// of arrays); reflectance() does no table lookup and no allocation, is const and thread-safe.
// It runs in float with polynomial exp/sin/cos (thin_film_kernel.h + lane_math.h, FastMath),
// vectorised over wavelengths, with an AVX2+FMA clone picked at load time on x86-64. Its
// error against the double reference solver is below 1e-5 in R (tests/thin_film_prepared_test).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "color/spectrum_sampled.h"
#include "optics/thin_film.h"
#include "optics/thin_film_kernel.h"

namespace morpho {

class PreparedThinFilm {
 public:
  static constexpr int kLanes = 8;

  // Evaluates every index of `film` at every wavelength; consecutive groups of
  // samples_per_value wavelengths are averaged into one output value. Throws InputError for an
  // empty or invalid wavelength list, a size not divisible by samples_per_value, or an index
  // table that does not cover the wavelengths.
  PreparedThinFilm(const ThinFilm& film, std::span<const double> wavelengths_nm, int samples_per_value = 1);
  // One value per bin of `grid`: the bin centre (samples_per_bin = 1), or the mean of
  // samples_per_bin stratified wavelengths min + (i + (k + 0.5) / K) * width.
  PreparedThinFilm(const ThinFilm& film, const SpectralGrid& grid, int samples_per_bin = 1);

  std::size_t value_count() const { return wavelengths_nm_.size() / samples_per_value_; }
  int samples_per_value() const { return samples_per_value_; }
  std::size_t layer_count() const { return layer_count_; }
  // Every evaluated wavelength (value_count() * samples_per_value()).
  const std::vector<double>& wavelengths_nm() const { return wavelengths_nm_; }

  // Unpolarised reflectance for light arriving from the ambient at cos(theta) = cos_theta
  // (clamped to [0, 1]; NaN counts as grazing, R = 1), one value per output (each clamped to
  // [0, 1]). out.size() must equal value_count() (else InputError). `thickness_scale` multiplies
  // every layer's thickness (>= 0; NaN counts as 0, the bare substrate).
  void reflectance(float cos_theta, std::span<float> out, float thickness_scale = 1.0f) const;
  void reflectance(float cos_theta, SampledSpectrum& out) const {
    reflectance(cos_theta, std::span<float>(out.data(), static_cast<std::size_t>(out.size())));
  }

  // The prepared data, for benchmarks and alternative kernels: block b holds layers
  // [b * (layer_count + 1), ... + layer_count) followed by the substrate.
  std::span<const FilmLayerLanes<float, kLanes>> lanes() const { return lanes_; }
  std::span<const float> ambient_n() const { return ambient_n_; }

 private:
  std::vector<double> wavelengths_nm_;
  int samples_per_value_ = 1;
  std::size_t layer_count_ = 0;
  std::vector<FilmLayerLanes<float, kLanes>> lanes_;
  std::vector<float> ambient_n_;  // padded to whole blocks
};

}  // namespace morpho
