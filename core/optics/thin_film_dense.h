// The render-time form of a thin film for wavelengths that change every sample (hero
// wavelength sampling): the stack's indices tabulated once on a dense grid (default 1 nm over
// 360-830 nm, like DenseSpectrum), interpolated per call, then the same vectorised float kernel
// as PreparedThinFilm.
//
//   DenseThinFilm film(thin_film_preset("morpho_like_chitin_air"));     // per material
//   film.reflectance(sample_wavelengths_nm, cos_theta, reflectance_out); // per shading sample
//
// reflectance() is const, thread-safe and allocation-free for stacks of up to kInlineLayers
// layers (deeper stacks use a per-thread buffer that grows once). Its error against the
// double solver is that of PreparedThinFilm plus the interpolation of n between grid points
// (exact where the source data are themselves linear between those points).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "optics/thin_film.h"

namespace morpho {

class DenseThinFilm {
 public:
  static constexpr std::size_t kInlineLayers = 31;

  // Evaluates every index at lambda_min + i * step (i = 0 .. ceil((max - min) / step)); throws
  // InputError for an invalid range or an index table that does not cover it.
  explicit DenseThinFilm(const ThinFilm& film, double lambda_min_nm = 360.0, double lambda_max_nm = 830.0,
                         double step_nm = 1.0);

  double lambda_min_nm() const { return lambda_min_nm_; }
  double lambda_max_nm() const { return lambda_max_nm_; }
  std::size_t layer_count() const { return thickness_nm_.size(); }

  // Unpolarised reflectance at each wavelength (clamped into [lambda_min, lambda_max]) for
  // light arriving from the ambient at cos(theta) = cos_theta (clamped to [0, 1]; NaN counts as
  // grazing, R = 1); each value clamped to [0, 1]. out.size() must equal wavelengths_nm.size().
  // `thickness_scale` multiplies every layer's thickness (>= 0; NaN counts as 0).
  void reflectance(std::span<const float> wavelengths_nm, float cos_theta, std::span<float> out,
                   float thickness_scale = 1.0f) const;

 private:
  double lambda_min_nm_, lambda_max_nm_, step_nm_;
  std::size_t points_ = 0;
  std::vector<double> thickness_nm_;
  // Layer-major tables [j * points + p] (j = layers is the substrate) of n and of n^2 - n0^2,
  // the latter prepared in double so that a layer of the ambient's index stays exactly 0.
  std::vector<float> n_re_, n_im_, eps_offset_re_;
  std::vector<float> ambient_n_;
};

}  // namespace morpho
