#include "render/spectral_basis.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "base/error.h"
#include "color/colorimetry.h"
#include "color/composite_basis.h"

namespace morpho {
namespace {

// pbrt-v4's visible-wavelength importance function, sech^2(0.0072 (l - 538)), renormalised
// to the render's range so the pdf integrates to one over it.
constexpr double kVisibleA = 0.0072;
constexpr double kVisibleCentre = 538.0;

constexpr int kHeroFilmBuckets = 40;     // 10 nm buckets over 380-780 nm
constexpr float kCompositeFilmStepNm = 5.0f;

}  // namespace

SpectralBasis::SpectralBasis(const SpectralSettings& settings, std::vector<float> spike_wavelengths_nm)
    : settings_(settings) {
  if (!(settings.lambda_min_nm >= 360.0f && settings.lambda_max_nm <= 830.0f &&
        settings.lambda_min_nm < settings.lambda_max_nm)) {
    throw InputError("spectral range must lie within 360-830 nm with min < max");
  }
  grid_ = {settings.lambda_min_nm, settings.lambda_max_nm, settings.samples};
  switch (settings.representation) {
    case SpectralRepresentation::Sampled: {
      grid_.validate();
      size_ = grid_.n;
      for (int i = 0; i < grid_.n; ++i) evaluation_wavelengths_.push_back(grid_.center_nm(i));
      grid_weights_ = xyz_weights(grid_);
      film_size_ = size_;
      film_wavelengths_ = evaluation_wavelengths_;
      break;
    }
    case SpectralRepresentation::Hero: {
      if (settings.samples < 1 || settings.samples > kMaxHeroWavelengths) {
        throw InputError("hero wavelength sampling takes 1 to " + std::to_string(kMaxHeroWavelengths) +
                         " wavelengths per sample");
      }
      size_ = settings.samples;
      grid_ = {settings.lambda_min_nm, settings.lambda_max_nm, kHeroFilmBuckets};
      film_size_ = grid_.n;
      for (int i = 0; i < grid_.n; ++i) film_wavelengths_.push_back(grid_.center_nm(i));
      break;
    }
    case SpectralRepresentation::Composite: {
      if (settings.fourier_terms < 1 || settings.fourier_terms > 64) {
        throw InputError("the composite representation takes 1 to 64 background coefficients");
      }
      // At most max_spikes, and what the fixed capacity holds (2M + K evaluation wavelengths);
      // SpectralScene keeps the strongest lines and says how many it dropped.
      const int capacity = std::max(0, std::min(settings.max_spikes, kMaxSpectralSamples - 2 * settings.fourier_terms));
      if (int(spike_wavelengths_nm.size()) > capacity) spike_wavelengths_nm.resize(size_t(capacity));
      // Q = 2M projection nodes: a least-squares fit of each reflectance's background rather
      // than an interpolation of M samples, which aliases fast oscillations (thick films).
      composite_ = std::make_unique<CompositeBasis>(settings.fourier_terms, spike_wavelengths_nm, settings.lambda_min_nm,
                                                    settings.lambda_max_nm, 2 * settings.fourier_terms);
      size_ = composite_->size();
      const std::span<const float> eval = composite_->evaluation_wavelengths();
      evaluation_wavelengths_.assign(eval.begin(), eval.end());
      film_size_ = size_;
      for (float l = settings.lambda_min_nm + 0.5f * kCompositeFilmStepNm; l < settings.lambda_max_nm; l += kCompositeFilmStepNm) {
        film_wavelengths_.push_back(l);
      }
      break;
    }
    case SpectralRepresentation::Auto:
      throw InputError("the automatic spectral representation must be resolved before the render starts");
  }
}

SpectralBasis::~SpectralBasis() = default;

void SpectralBasis::reflectance_from_values(const float* values, SampledSpectrum& out) const {
  out = SampledSpectrum::uninitialized(size_);
  if (composite_) composite_->coefficients_from_values(values, out.data());
  else std::copy_n(values, size_, out.data());
}

SampledSpectrum SpectralBasis::reflectance_from_dense(const DenseSpectrum& reflectance) const {
  assert(!stochastic());
  if (composite_) {
    SampledSpectrum out = SampledSpectrum::uninitialized(size_);
    composite_->coefficients_from_function(reflectance, out.data());
    return out;
  }
  std::vector<float> values(evaluation_wavelengths_.size());
  for (size_t i = 0; i < values.size(); ++i) values[i] = reflectance(evaluation_wavelengths_[i]);
  SampledSpectrum out;
  reflectance_from_values(values.data(), out);
  return out;
}

SampledSpectrum SpectralBasis::emission_from_dense(const DenseSpectrum& emission) const {
  assert(!stochastic());
  if (composite_) {
    SampledSpectrum out = SampledSpectrum::uninitialized(size_);
    composite_->coefficients_from_emission(emission, out.data());
    return out;
  }
  return sampled_from_dense_box(emission, grid_);  // bin averages keep the energy of spikes
}

void SpectralBasis::add_product(SampledSpectrum& acc, const SampledSpectrum& radiance,
                                const SampledSpectrum& reflectance, float scale) const {
  if (acc.size() == 0) acc = SampledSpectrum(size_, 0.0f);
  if (composite_) {
    SampledSpectrum product = SampledSpectrum::uninitialized(size_);
    composite_->multiply(radiance.data(), reflectance.data(), product.data());
    acc.add_scaled(product, scale);
    return;
  }
  float* __restrict a = acc.data();
  const float* __restrict r = radiance.data();
  const float* __restrict f = reflectance.data();
  for (int i = 0; i < size_; ++i) a[i] += r[i] * f[i] * scale;  // no std::fma: a libm call without -mfma
}

Vec3 SpectralBasis::xyz(const SampledSpectrum& radiance, const PathWavelengths* wavelengths) const {
  if (radiance.size() == 0) return {};
  if (settings_.representation == SpectralRepresentation::Sampled) return xyz_from_sampled(radiance, grid_weights_);
  if (composite_) return composite_->xyz(radiance.data());
  assert(wavelengths != nullptr);
  const ColorMatchingFunctions& cmf = color_matching_functions();
  Vec3 sum;
  for (int i = 0; i < wavelengths->n; ++i) {
    const float w = radiance[i] * wavelengths->weight[i];
    const float l = wavelengths->lambda_nm[i];
    sum += Vec3(cmf.x(l), cmf.y(l), cmf.z(l)) * w;
  }
  return sum;
}

void SpectralBasis::sample_wavelengths(float u, PathWavelengths& out) const {
  assert(stochastic());
  const double t0 = std::tanh(kVisibleA * (settings_.lambda_min_nm - kVisibleCentre));
  const double t1 = std::tanh(kVisibleA * (settings_.lambda_max_nm - kVisibleCentre));
  out.n = size_;
  for (int i = 0; i < size_; ++i) {
    // One offset u in [0, 1) places wavelength i in stratum i: (i + u) / N (as pbrt-v4's
    // SampleVisibleWavelengths, with the hero's offset as the stratified 1D sample).
    const double ui = (double(i) + u) / size_;
    const double lambda = kVisibleCentre + std::atanh(t0 + ui * (t1 - t0)) / kVisibleA;
    const double c = std::cosh(kVisibleA * (lambda - kVisibleCentre));
    const double pdf = kVisibleA / (c * c * (t1 - t0));
    out.lambda_nm[i] = float(std::clamp(lambda, double(settings_.lambda_min_nm), double(settings_.lambda_max_nm)));
    out.weight[i] = float(1.0 / (pdf * size_));
  }
}

void SpectralBasis::splat(const SampledSpectrum& radiance, const PathWavelengths* wavelengths, float* pixel) const {
  if (radiance.size() == 0) return;
  if (settings_.representation == SpectralRepresentation::Hero) {
    // Each wavelength's estimate of the spectral radiance lands in its bucket; averaged over the
    // samples, bucket b converges to the bucket mean of the spectrum.
    const float inv_width = 1.0f / grid_.bin_width_nm();
    for (int i = 0; i < wavelengths->n; ++i) {
      const int b = std::clamp(int((wavelengths->lambda_nm[i] - grid_.lambda_min_nm) * inv_width), 0, grid_.n - 1);
      pixel[b] += radiance[i] * wavelengths->weight[i] * inv_width;
    }
    return;
  }
  for (int i = 0; i < size_; ++i) pixel[i] += radiance[i];
}

void SpectralBasis::film_values(const float* pixel, float* values) const {
  if (!composite_) {
    std::copy_n(pixel, film_size_, values);
    return;
  }
  // Background evaluated at the channel wavelengths; each spike's power spread over its channel.
  for (size_t c = 0; c < film_wavelengths_.size(); ++c) values[c] = composite_->background_value(pixel, film_wavelengths_[c]);
  const std::span<const float> spikes = composite_->spike_wavelengths();
  for (size_t k = 0; k < spikes.size(); ++k) {
    const int c = std::clamp(int((spikes[k] - settings_.lambda_min_nm) / kCompositeFilmStepNm), 0, int(film_wavelengths_.size()) - 1);
    values[c] += pixel[composite_->num_background() + int(k)] / kCompositeFilmStepNm;
  }
  // The background is non-negative at its nodes (clamp_nonnegative), but a cosine series can
  // dip between them: the output channels are clamped too.
  for (size_t c = 0; c < film_wavelengths_.size(); ++c) values[c] = std::max(values[c], 0.0f);
}

float SpectralBasis::clamp_nonnegative(SampledSpectrum& radiance) const {
  if (radiance.size() == 0) return 0.0f;
  if (composite_) return composite_->clamp_nonnegative(radiance.data());
  return 0.0f;  // products and sums of non-negative values stay non-negative
}

std::vector<float> SpectralBasis::spike_wavelengths_nm() const {
  if (!composite_) return {};
  const std::span<const float> s = composite_->spike_wavelengths();
  return {s.begin(), s.end()};
}

}  // namespace morpho
