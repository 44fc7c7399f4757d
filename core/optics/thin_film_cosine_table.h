// A prepared film's reflectance tabulated against cos(theta) at its fixed wavelengths, read by
// linear interpolation: every evaluation of a film lobe at deterministic wavelengths (the path's
// at the half vector or the mirror's cos_o, next-event estimation's, the colour passes' at the
// view angle; render/spectral_sample.h film_values) reads it instead of multiplying the stack's
// transfer matrices per wavelength (~9 % of the gold bug's render). The table is made as fine
// as it needs to be: its resolution doubles from 256 intervals until the interpolation differs
// from the kernel by at most `tolerance` at every interval's midpoint and quarter points (where a
// linear interpolant's error peaks), up to kMaxIntervals; a film that oscillates faster than that in cos (a thick
// stack) gets no table (valid() is false) and its callers keep the exact kernel.
//
//   FilmCosineTable table(prepared);                 // per film and render
//   if (table.valid()) table.reflectance(cos_o, out);  // out: prepared.value_count() values
#pragma once

#include <cstddef>
#include <vector>

#include "optics/thin_film_prepared.h"

namespace morpho {

class FilmCosineTable {
 public:
  static constexpr int kMinIntervals = 256;
  static constexpr int kMaxIntervals = 8192;
  // 2e-5: the kernel's own error against the double reference solver (thin_film_prepared.h),
  // 20x below the smallest step of a half-float EXR channel near 0.5 (2.4e-4).
  static constexpr float kDefaultTolerance = 2e-5f;

  explicit FilmCosineTable(const PreparedThinFilm& film, float tolerance = kDefaultTolerance);

  bool valid() const { return intervals_ > 0; }
  int intervals() const { return intervals_; }
  std::size_t value_count() const { return values_; }
  // The worst difference from the kernel found while building (0 for an invalid table).
  float build_error() const { return build_error_; }
  // R at cos_theta, clamped to [0, 1] as PreparedThinFilm::reflectance clamps it (NaN: 0).
  // out holds value_count() floats. Only for a valid table.
  void reflectance(float cos_theta, float* out) const;
  // Node i's value_count() values (cos = i / intervals()), i in [0, intervals()]. Only for a
  // valid table (render/film_white_response.h tabulates what the colour passes make of them).
  const float* row(int i) const { return &table_[size_t(i) * values_]; }

 private:
  int intervals_ = 0;
  std::size_t values_ = 0;
  float build_error_ = 0.0f;
  std::vector<float> table_;  // (intervals_ + 1) rows of values_ floats, row i at cos = i / intervals_
};

}  // namespace morpho
