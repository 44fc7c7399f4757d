// Everything spectral that a render precomputes once (Dong et al. 2006: lights carry both
// forms, precomputed when the scene is built): the representation, each light's and the world's
// spectral form (their SPD, or their RGB upsampled), the RGB primaries for converting an RGB
// part into a spectrum, the material spectra in coefficient form, and the films prepared at the
// wavelengths where they will be evaluated. Read-only while rendering.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <vector>

#include "color/spectrum_dense.h"
#include "color/spectrum_sampled.h"
#include "optics/thin_film_cosine_table.h"
#include "optics/thin_film_dense.h"
#include "optics/thin_film_prepared.h"
#include "render/film_white_response.h"
#include "render/render_settings.h"
#include "render/scene.h"
#include "render/spectral_basis.h"

namespace morpho {

class SpectralScene {
 public:
  // Throws InputError for invalid spectral settings or films that do not cover the range.
  SpectralScene(const Scene& scene, const RenderSettings& settings);

  // False when the render does no spectral work (RGB modes, or hybrid without spectral elements).
  bool has_basis() const { return basis_ != nullptr; }
  // Composite: emission lines of the lights beyond max_spikes (or the basis's capacity) that
  // were left out, the weakest first; 0 otherwise. The renderer warns about them.
  int dropped_spikes() const { return dropped_spikes_; }
  const SpectralBasis& basis() const { return *basis_; }
  const Scene& scene() const { return scene_; }

  // Premultiplied dense forms in the radiometric convention.
  const DenseSpectrum& light_dense(size_t light) const { return light_dense_[light]; }
  const DenseSpectrum& world_dense() const { return world_dense_; }
  const DenseSpectrum& primary_dense(int channel) const { return primary_dense_[channel]; }
  // The path integrator's linear RGB -> spectrum basis S_c (color/smooth_rgb_basis.h), and the
  // spectral form of each material's RGB emission (its RGB upsampled as an illuminant, as spectral
  // mode upsamples it; empty spectrum for materials without RGB emission), by Material::id.
  const DenseSpectrum& smooth_primary_dense(int channel) const { return smooth_dense_[channel]; }
  const DenseSpectrum& material_emission_dense(int id) const { return material_emission_dense_[size_t(id)]; }

  // Deterministic bases: the same in coefficients.
  const SampledSpectrum& light(size_t l) const { return light_coeffs_[l]; }
  const SampledSpectrum& world() const { return world_coeffs_; }
  const SampledSpectrum& primary(int channel) const { return primary_coeffs_[channel]; }
  const SampledSpectrum& smooth_primary(int channel) const { return smooth_coeffs_[channel]; }
  const SampledSpectrum& material_emission(int id) const { return material_emission_coeffs_[size_t(id)]; }
  // True when an RGB part reaching a spectral element is upsampled per conversion by
  // Jakob–Hanika, as spectral mode upsamples RGB lights (else linearly through the primaries).
  bool converts_rgb_by_sigmoid() const { return converts_rgb_by_sigmoid_; }
  // Deterministic bases: the sRGB white (D65 / Y_D65) at the evaluation wavelengths, per bin its
  // bin average (Sampled) or its value at the node (Composite).
  const float* white_values() const { return white_values_.data(); }
  const SampledSpectrum& reflectance(int spectrum) const { return reflectance_coeffs_[size_t(spectrum)]; }
  const SampledSpectrum& emission(int spectrum) const { return emission_coeffs_[size_t(spectrum)]; }
  // A material spectrum's values at the basis's evaluation wavelengths.
  const float* reflectance_values(int spectrum) const { return reflectance_values_[size_t(spectrum)].data(); }

  // Films: the authored stack, and prepared forms for the deterministic evaluation wavelengths,
  // the three RGB-shortcut wavelengths and the CMF integration grid.
  const ThinFilm& film(int id) const { return scene_.films()[size_t(id)]; }
  const PreparedThinFilm& film_at_evaluation(int id) const { return *films_at_evaluation_[size_t(id)]; }
  const DenseThinFilm& film_dense(int id) const { return *films_dense_[size_t(id)]; }  // Hero
  // film_at_evaluation(id) tabulated against cos for every film evaluation (made on first use, once
  // per render); null for Hero (no fixed wavelengths) and for films the table cannot follow.
  const FilmCosineTable* film_cosine_table(int id) const;
  // What the Glossy Color pass makes of that table (render/film_white_response.h), made on first
  // use; null where the film has no cosine table and for bases other than Sampled.
  const FilmWhiteResponseTable* film_white_response(int id) const;
  const PreparedThinFilm& film_rgb3(int id) const { return *films_rgb3_[size_t(id)]; }
  const PreparedThinFilm& film_integrated(int id) const { return *films_integrated_[size_t(id)]; }
  // rgb = sum_i R(lambda_i) w_i over the integration grid: the linear sRGB of a reflectance
  // under D65 (white -> (1, 1, 1)).
  std::span<const Rgb> integration_weights() const { return integration_weights_; }
  // A film's mean reflectance at normal incidence over 400-700 nm: how the path integrator
  // weighs a film lobe against the material's other lobes (an estimate; any positive value is
  // unbiased).
  float film_albedo(int id) const { return film_albedo_[size_t(id)]; }

 private:
  int dropped_spikes_ = 0;
  const Scene& scene_;
  std::unique_ptr<SpectralBasis> basis_;
  std::vector<DenseSpectrum> light_dense_;
  DenseSpectrum world_dense_;
  DenseSpectrum primary_dense_[3];
  std::vector<SampledSpectrum> light_coeffs_;
  SampledSpectrum world_coeffs_;
  SampledSpectrum primary_coeffs_[3];
  DenseSpectrum smooth_dense_[3];
  SampledSpectrum smooth_coeffs_[3];
  std::vector<DenseSpectrum> material_emission_dense_;
  std::vector<SampledSpectrum> material_emission_coeffs_;
  std::vector<float> film_albedo_;
  bool converts_rgb_by_sigmoid_ = false;
  std::vector<float> white_values_;
  std::vector<SampledSpectrum> reflectance_coeffs_, emission_coeffs_;
  std::vector<std::vector<float>> reflectance_values_;
  std::vector<std::unique_ptr<PreparedThinFilm>> films_at_evaluation_, films_rgb3_, films_integrated_;
  std::vector<std::unique_ptr<DenseThinFilm>> films_dense_;
  struct LazyCosineTable {
    std::once_flag made;
    std::unique_ptr<FilmCosineTable> table;
    std::atomic<bool> ready{false};  // set after `made` ran: later lookups skip std::call_once
  };
  std::vector<std::unique_ptr<LazyCosineTable>> film_cosine_tables_;  // per film, deterministic bases
  struct LazyWhiteResponse {
    std::once_flag made;
    std::unique_ptr<FilmWhiteResponseTable> table;
  };
  std::vector<std::unique_ptr<LazyWhiteResponse>> film_white_responses_;  // per film, beside the cosine tables
  std::vector<Rgb> integration_weights_;
};

// Which spectral representation a scene gets, and whether spectral work is needed at all.
bool render_needs_spectral_basis(const Scene& scene, const RenderSettings& settings);

}  // namespace morpho
