#include "render/spectral_sample.h"

#include <algorithm>

#include "color/colorimetry.h"
#include "color/illuminant.h"
#include "color/upsampling_jakob_hanika.h"
#include "render/render_mode.h"

namespace morpho {

SpectralSample::SpectralSample(const SpectralScene* scene) : scene_(scene) {
  if (!scene || !scene->has_basis()) return;
  basis_ = &scene->basis();
  stochastic_ = basis_->stochastic();
  if (stochastic_) {
    const Scene& s = scene->scene();
    lights_.resize(s.lights().size());
    light_stamp_.assign(s.lights().size(), 0);
    reflectances_.resize(s.spectra().size());
    reflectance_stamp_.assign(s.spectra().size(), 0);
    const size_t materials = s.shading_materials().size();
    material_emission_.resize(materials);
    material_emission_stamp_.assign(materials, 0);
  }
}

void SpectralSample::begin(float u) {
  if (!stochastic_) return;
  basis_->sample_wavelengths(u, wavelengths_);
  ++generation_;  // invalidates every cache
}

std::span<const float> SpectralSample::evaluation_wavelengths() const {
  if (stochastic_) return {wavelengths_.lambda_nm, size_t(wavelengths_.n)};
  return basis_->evaluation_wavelengths();
}

const SampledSpectrum& SpectralSample::cached(std::vector<SampledSpectrum>& cache, std::vector<uint32_t>& stamp,
                                              size_t i, const DenseSpectrum& dense) {
  if (stamp[i] != generation_) {
    SampledSpectrum& s = cache[i];
    s = SampledSpectrum::uninitialized(wavelengths_.n);
    for (int k = 0; k < wavelengths_.n; ++k) s[k] = dense(wavelengths_.lambda_nm[k]);
    stamp[i] = generation_;
  }
  return cache[i];
}

const SampledSpectrum& SpectralSample::light(size_t l) {
  if (!stochastic_) return scene_->light(l);
  return cached(lights_, light_stamp_, l, scene_->light_dense(l));
}

const SampledSpectrum& SpectralSample::world() {
  if (!stochastic_) return scene_->world();
  if (world_stamp_ != generation_) {
    world_ = SampledSpectrum::uninitialized(wavelengths_.n);
    for (int k = 0; k < wavelengths_.n; ++k) world_[k] = scene_->world_dense()(wavelengths_.lambda_nm[k]);
    world_stamp_ = generation_;
  }
  return world_;
}

const SampledSpectrum& SpectralSample::reflectance(int spectrum) {
  if (!stochastic_) return scene_->reflectance(spectrum);
  return cached(reflectances_, reflectance_stamp_, size_t(spectrum), scene_->scene().spectra()[size_t(spectrum)]);
}

const SampledSpectrum& SpectralSample::emission(int spectrum) {
  // Point values at the sample's wavelengths serve as both forms for Hero.
  return stochastic_ ? reflectance(spectrum) : scene_->emission(spectrum);
}

const float* SpectralSample::reflectance_values(int spectrum) {
  if (!stochastic_) return scene_->reflectance_values(spectrum);
  return reflectance(spectrum).data();
}

void SpectralSample::film_values(int film, float cos_theta, float* out, float thickness_scale) {
  if (!stochastic_) {
    // The film's cosine table where it has one (the authored thicknesses: a Thickness Scale other
    // than 1 changes the function): within 2e-5 of the kernel at every cosine and wavelength
    // (optics/thin_film_cosine_table.h), a linear interpolation instead of the transfer-matrix
    // product per evaluation.
    if (thickness_scale == 1.0f) {
      if (const FilmCosineTable* table = scene_->film_cosine_table(film)) {
        table->reflectance(cos_theta, out);
        return;
      }
    }
    const PreparedThinFilm& prepared = scene_->film_at_evaluation(film);
    prepared.reflectance(cos_theta, {out, prepared.value_count()}, thickness_scale);
    return;
  }
  const size_t n = size_t(wavelengths_.n);
  scene_->film_dense(film).reflectance({wavelengths_.lambda_nm, n}, cos_theta, {out, n}, thickness_scale);
}

namespace {
constexpr size_t kArenaBlockFloats = 16 * kMaxSpectralSamples;
}  // namespace

float* SpectralSample::arena_allocate(size_t n) {
  if (arena_block_ < arena_.size() && arena_used_ + n > kArenaBlockFloats) ++arena_block_, arena_used_ = 0;
  if (arena_block_ == arena_.size()) arena_.push_back(std::make_unique<float[]>(kArenaBlockFloats));
  float* out = arena_[arena_block_].get() + arena_used_;
  arena_used_ += n;
  return out;
}

const float* SpectralSample::upsampled_reflectance_values(Rgb rgb) {
  const std::span<const float> lambda = evaluation_wavelengths();
  const SigmoidPolynomial c = upsampling_cache_->coefficients(rgb);
  float* out = arena_allocate(lambda.size());
  // Point values at the evaluation wavelengths, as a material spectrum's reflectance_values().
  for (size_t k = 0; k < lambda.size(); ++k) out[k] = c(lambda[k]);
  return out;
}

Rgb SpectralSample::upsampled_reflectance_rgb_shortcut(Rgb rgb) {
  const SigmoidPolynomial c = upsampling_cache_->coefficients(rgb);
  return {c(kRgbShortcutWavelengthsNm[0]), c(kRgbShortcutWavelengthsNm[1]), c(kRgbShortcutWavelengthsNm[2])};
}

SampledSpectrum SpectralSample::spectral_from_rgb(Rgb rgb) {
  if (rgb.is_black()) return SampledSpectrum(basis_->size(), 0.0f);
  if (scene_->converts_rgb_by_sigmoid() && std::min({rgb.r, rgb.g, rgb.b}) >= 0.0f && rgb.is_finite()) {
    // scale * sigmoid(c0 l^2 + c1 l + c2) * D65(l) / Y_D65 (upsampling_jakob_hanika.h), from the
    // coefficient table alone (~80 ns; its round-trip error, < 1e-3, is far below a bin's).
    const RgbIlluminantSpectrum s = jakob_hanika_illuminant(rgb, /*refined=*/false);
    const std::span<const float> lambda = evaluation_wavelengths();
    const float* white = scene_->white_values();
    if (stochastic_) {
      if (white_stamp_ != generation_) {
        const DenseSpectrum& dense = srgb_white_emission();
        for (size_t k = 0; k < lambda.size(); ++k) white_[k] = dense(lambda[k]);
        white_stamp_ = generation_;
      }
      white = white_;
    }
    float values[kMaxSpectralSamples];
    for (size_t k = 0; k < lambda.size(); ++k) values[k] = s.scale * s.shape(lambda[k]) * white[k];
    SampledSpectrum out;
    basis_->reflectance_from_values(values, out);  // identity except Composite (projection)
    return out;
  }
  const SampledSpectrum* primary[3];
  primaries(primary);
  SampledSpectrum out(basis_->size(), 0.0f);
  for (int c = 0; c < 3; ++c)
    if (rgb[c] != 0.0f) out.add_scaled(*primary[c], rgb[c]);
  return out;
}

void SpectralSample::primaries(const SampledSpectrum* out[3]) {
  if (!stochastic_) {
    for (int c = 0; c < 3; ++c) out[c] = &scene_->primary(c);
    return;
  }
  if (primaries_stamp_ != generation_) {
    for (int c = 0; c < 3; ++c) {
      primaries_[c] = SampledSpectrum::uninitialized(wavelengths_.n);
      for (int k = 0; k < wavelengths_.n; ++k) primaries_[c][k] = scene_->primary_dense(c)(wavelengths_.lambda_nm[k]);
    }
    primaries_stamp_ = generation_;
  }
  for (int c = 0; c < 3; ++c) out[c] = &primaries_[c];
}

void SpectralSample::add_spectral_from_rgb_linear(Rgb rgb, SampledSpectrum& out) {
  if (out.size() == 0) out = SampledSpectrum(basis_->size(), 0.0f);
  if (rgb.is_black()) return;
  if (!stochastic_) {
    for (int c = 0; c < 3; ++c)
      if (rgb[c] != 0.0f) out.add_scaled(scene_->smooth_primary(c), rgb[c]);
    return;
  }
  if (smooth_stamp_ != generation_) {
    for (int c = 0; c < 3; ++c) {
      smooth_[c] = SampledSpectrum::uninitialized(wavelengths_.n);
      for (int k = 0; k < wavelengths_.n; ++k) smooth_[c][k] = scene_->smooth_primary_dense(c)(wavelengths_.lambda_nm[k]);
    }
    smooth_stamp_ = generation_;
  }
  for (int c = 0; c < 3; ++c)
    if (rgb[c] != 0.0f) out.add_scaled(smooth_[c], rgb[c]);
}

const SampledSpectrum& SpectralSample::smooth_white() {
  // Deterministic bases: one white for the whole render (stamp 1, never a Hero generation's
  // concern); Hero: one per sample's wavelengths.
  const uint32_t stamp = stochastic_ ? generation_ : 1u;
  if (smooth_white_stamp_ != stamp || smooth_white_.size() == 0) {
    smooth_white_ = SampledSpectrum();
    add_spectral_from_rgb_linear(Rgb(1.0f), smooth_white_);
    smooth_white_stamp_ = stamp;
  }
  return smooth_white_;
}

void SpectralSample::add_spectral_from_rgb(Rgb rgb, SampledSpectrum& out, bool use_primaries) {
  if (out.size() == 0) out = SampledSpectrum(basis_->size(), 0.0f);
  if (rgb.is_black()) return;
  if (!use_primaries) {
    out += spectral_from_rgb(rgb);  // Jakob-Hanika per conversion (or primaries where it cannot)
    return;
  }
  const SampledSpectrum* primary[3];
  primaries(primary);
  for (int c = 0; c < 3; ++c)
    if (rgb[c] != 0.0f) out.add_scaled(*primary[c], rgb[c]);
}

const SampledSpectrum& SpectralSample::material_emission(int id) {
  if (!stochastic_) return scene_->material_emission(id);
  if (material_emission_stamp_[size_t(id)] != generation_) {
    SampledSpectrum& s = material_emission_[size_t(id)];
    s = SampledSpectrum::uninitialized(wavelengths_.n);
    const DenseSpectrum& dense = scene_->material_emission_dense(id);
    for (int k = 0; k < wavelengths_.n; ++k) s[k] = dense(wavelengths_.lambda_nm[k]);
    material_emission_stamp_[size_t(id)] = generation_;
  }
  return material_emission_[size_t(id)];
}

Rgb SpectralSample::rgb_from_spectral(const SampledSpectrum& spectral) const {
  if (spectral.size() == 0) return {};
  return linear_srgb_from_xyz(basis_->xyz(spectral, wavelengths()));
}

}  // namespace morpho
