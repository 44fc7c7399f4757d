#include "render/film.h"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "color/colorimetry.h"

namespace morpho {

Film::Film(int width, int height, const SpectralBasis* basis, bool keep_parts, bool keep_spectrum)
    : width_(width),
      height_(height),
      basis_(basis),
      keep_parts_(basis != nullptr && keep_parts),
      keep_spectrum_(basis != nullptr && keep_spectrum) {
  const size_t n = size_t(width) * height;
  parallel_zero(rgb_sum_, n * 3);
  parallel_zero(coverage_sum_, n);
  count_.assign(n, 0u);
  if (keep_parts_) {
    parallel_zero(spectral_xyz_sum_, n * 3);
    spectral_count_.assign(n, 0u);
  }
  if (keep_spectrum_) parallel_zero(spectrum_sum_, n * size_t(basis_->film_size()));
}

float Film::add_sample(int x, int y, const Radiance& radiance, float coverage, const PathWavelengths* wavelengths) {
  const size_t i = size_t(y) * width_ + x;
  Rgb rgb = radiance.rgb;
  coverage_sum_[i] += coverage;
  count_[i] += 1;
  float clamped = 0.0f;
  if (basis_ && radiance.has_spectral()) {
    SampledSpectrum spectral = radiance.spectral;
    clamped = basis_->clamp_nonnegative(spectral);
    const Vec3 xyz = basis_->xyz(spectral, wavelengths);
    if (keep_parts_) {
      spectral_xyz_sum_[3 * i + 0] += xyz.x;
      spectral_xyz_sum_[3 * i + 1] += xyz.y;
      spectral_xyz_sum_[3 * i + 2] += xyz.z;
      spectral_count_[i] += 1;
    } else {
      rgb += linear_srgb_from_xyz(xyz);  // RGB part + RGB(spectral part), per sample
    }
    if (keep_spectrum_) basis_->splat(spectral, wavelengths, &spectrum_sum_[i * size_t(basis_->film_size())]);
  }
  rgb_sum_[3 * i + 0] += rgb.r;
  rgb_sum_[3 * i + 1] += rgb.g;
  rgb_sum_[3 * i + 2] += rgb.b;
  return clamped;
}

FilmPasses Film::resolve(bool transparent, bool rows_bottom_up) const {
  const size_t n = size_t(width_) * height_;
  const int fs = keep_spectrum_ ? basis_->film_size() : 0;                               // floats stored per pixel
  const size_t channels = keep_spectrum_ ? basis_->film_wavelengths_nm().size() : 0;  // values output per pixel
  const bool passes = keep_parts_;
  FilmPasses out;
  out.combined.resize(n * 4);
  if (passes) {
    out.rgb_part.resize(n * 3);
    out.spectral_part.resize(n * 3);
    out.spectral_mask.resize(n);
  }
  if (keep_spectrum_) out.spectrum.resize(n * channels);
  tbb::parallel_for(0, height_, [&](int y) {
    const int out_y = rows_bottom_up ? height_ - 1 - y : y;
    for (int x = 0; x < width_; ++x) {
      const size_t i = size_t(y) * width_ + x, o = size_t(out_y) * width_ + x;
      const float inv = count_[i] ? 1.0f / float(count_[i]) : 0.0f;
      const Rgb rgb(rgb_sum_[3 * i] * inv, rgb_sum_[3 * i + 1] * inv, rgb_sum_[3 * i + 2] * inv);
      Rgb total = rgb;
      if (passes) {
        const Rgb spectral = linear_srgb_from_xyz(
            Vec3(spectral_xyz_sum_[3 * i], spectral_xyz_sum_[3 * i + 1], spectral_xyz_sum_[3 * i + 2]) * inv);
        total += spectral;  // the final image: RGB part + RGB(spectral part)
        for (int c = 0; c < 3; ++c) {
          out.rgb_part[3 * o + c] = rgb[c];
          out.spectral_part[3 * o + c] = spectral[c];
        }
        out.spectral_mask[o] = float(spectral_count_[i]) * inv;
      }
      if (keep_spectrum_) {
        float* dst = &out.spectrum[o * channels];
        basis_->film_values(&spectrum_sum_[i * size_t(fs)], dst);
        for (size_t k = 0; k < channels; ++k) dst[k] *= inv;
      }
      for (int c = 0; c < 3; ++c) out.combined[4 * o + c] = total[c];
      // Pixels no sample reached (a cancelled render) stay transparent black.
      out.combined[4 * o + 3] = count_[i] == 0 ? 0.0f : (transparent ? coverage_sum_[i] * inv : 1.0f);
    }
  });
  return out;
}

}  // namespace morpho
