// The intermediate image (Dong et al. 2006): per pixel the RGB part and the spectral part of the
// accumulated radiance, the coverage, and how many samples went spectral. The spectral part is
// kept as its XYZ (exact for every representation) and, when asked for, as the basis's per-pixel
// spectrum. When no output needs the two parts apart (only Combined), each sample's spectral
// part is converted at the film and summed with its RGB part: the same sum, since the
// conversion is linear, without a second image in memory (page faults dominate the film's cost
// on large frames). Each pixel belongs to exactly one tile, so tiles write without locks.
#pragma once

#include <cstdint>
#include <vector>

#include "base/pixel_buffer.h"
#include "render/radiance.h"
#include "render/spectral_basis.h"

namespace morpho {

// Without spectral work only `combined` is filled (the RGB part is all of it).
struct FilmPasses {
  PixelBuffer combined;       // RGBA: RGB part + RGB(spectral part), alpha = coverage or 1
  PixelBuffer rgb_part;       // RGB
  PixelBuffer spectral_part;  // RGB of the spectral part
  PixelBuffer spectral_mask;  // fraction of samples that carried a spectral part
  PixelBuffer spectrum;       // per pixel film_size() values at the basis's film wavelengths
};

class Film {
 public:
  // basis may be null (no spectral work in this render). keep_parts keeps the RGB and spectral
  // parts apart (the hybrid passes); keep_spectrum keeps the per-pixel spectrum (the basis's
  // film channels) as well.
  Film(int width, int height, const SpectralBasis* basis, bool keep_parts, bool keep_spectrum);

  int width() const { return width_; }
  int height() const { return height_; }
  // Returns the energy (value * nm) that making the spectral part non-negative added.
  float add_sample(int x, int y, const Radiance& radiance, float coverage, const PathWavelengths* wavelengths);
  // add_sample of a radiance with no spectral part (which adds no clamped energy: 0 returned
  // there), inline: the sky samples of a constant world (renderer.cpp's tile loop), ~90 % of
  // Fig. 2a's camera samples, paid a call and the spectral test each (61 instructions a sample).
  void add_rgb_sample(int x, int y, Rgb rgb, float coverage) {
    const size_t i = size_t(y) * width_ + x;
    coverage_sum_[i] += coverage;
    count_[i] += 1;
    rgb_sum_[3 * i + 0] += rgb.r;
    rgb_sum_[3 * i + 1] += rgb.g;
    rgb_sum_[3 * i + 2] += rgb.b;
  }
  // add_rgb_sample(x + k, y, rgb, 0) for every bit k of lanes (k < 8): a camera packet's sky
  // samples, with the row's addresses made once. Coverage 0 leaves the coverage sums as they are
  // (they start at +0 and only ever add coverages >= 0, so += 0 changes no bit): not touched.
  void add_rgb_samples(int x, int y, uint32_t lanes, Rgb rgb) {
    const size_t i0 = size_t(y) * width_ + x;
    uint32_t* count = count_.data() + i0;
    float* sum = rgb_sum_.data() + 3 * i0;
    for (int k = 0; k < 8; ++k) {
      if (!(lanes >> k & 1u)) continue;
      count[k] += 1;
      sum[3 * k + 0] += rgb.r;
      sum[3 * k + 1] += rgb.g;
      sum[3 * k + 2] += rgb.b;
    }
  }
  // Means per pixel, row 0 at the top (or at the bottom, Blender's order, with
  // rows_bottom_up), in parallel. Every value is finite: the integrator drops non-finite samples
  // before they reach the film.
  FilmPasses resolve(bool transparent, bool rows_bottom_up = false) const;
  uint32_t samples(int x, int y) const { return count_[size_t(y) * width_ + x]; }

 private:
  int width_, height_;
  const SpectralBasis* basis_;
  bool keep_parts_ = false, keep_spectrum_ = false;
  PixelBuffer rgb_sum_;           // 3 per pixel: the RGB part, or everything without keep_parts
  PixelBuffer spectral_xyz_sum_;  // 3 per pixel
  PixelBuffer spectrum_sum_;      // film_size per pixel
  PixelBuffer coverage_sum_;
  std::vector<uint32_t> count_, spectral_count_;
};

}  // namespace morpho
