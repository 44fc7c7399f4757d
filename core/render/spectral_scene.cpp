#include "render/spectral_scene.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "color/colorimetry.h"
#include "color/illuminant.h"
#include "color/smooth_rgb_basis.h"
#include "color/spike_detection.h"
#include "color/upsampling.h"
#include "render/render_mode.h"

namespace morpho {
namespace {

std::vector<double> as_double(std::span<const float> values) { return {values.begin(), values.end()}; }

bool scene_has_films(const Scene& scene) { return !scene.films().empty(); }

}  // namespace

bool render_needs_spectral_basis(const Scene& scene, const RenderSettings& settings) {
  switch (settings.mode) {
    case RenderMode::Spectral:
      return true;
    case RenderMode::Hybrid:
      return scene.has_spectral_elements();
    case RenderMode::Rgb:
    case RenderMode::RgbIntegrated:
      return false;
  }
  return false;
}

SpectralScene::SpectralScene(const Scene& scene, const RenderSettings& settings) : scene_(scene) {
  const SpectralSettings& ss = settings.spectral;
  if (scene_has_films(scene)) {
    std::vector<double> visible;
    for (double nm = 400.0; nm <= 700.0; nm += 20.0) visible.push_back(nm);
    for (const ThinFilm& film : scene.films()) {
      const PreparedThinFilm prepared(film, visible);
      std::vector<float> r(prepared.value_count());
      prepared.reflectance(1.0f, r);
      double mean = 0.0;
      for (float v : r) mean += v;
      film_albedo_.push_back(std::max(0.02f, float(mean / double(r.size()))));
    }
    // The RGB modes' film reductions: three fixed wavelengths, and the CMF integration grid.
    const std::vector<double> rgb3(std::begin(kRgbShortcutWavelengthsNm), std::end(kRgbShortcutWavelengthsNm));
    SpectralGrid grid{ss.lambda_min_nm, ss.lambda_max_nm, std::clamp(ss.samples, 1, kMaxSpectralSamples)};
    grid.validate();
    std::vector<double> grid_nm;
    for (int i = 0; i < grid.n; ++i) grid_nm.push_back(grid.center_nm(i));
    if (settings.mode == RenderMode::Rgb || settings.mode == RenderMode::RgbIntegrated) {
      for (const ThinFilm& film : scene.films()) {
        films_rgb3_.push_back(std::make_unique<PreparedThinFilm>(film, rgb3));
        // Integration honours film_samples_per_bin like the sampled representation does.
        films_integrated_.push_back(ss.film_samples_per_bin > 1 ? std::make_unique<PreparedThinFilm>(film, grid, ss.film_samples_per_bin)
                                                                : std::make_unique<PreparedThinFilm>(film, grid_nm));
      }
      // w_i = M_srgb * integral over bin i of cmf * D65 / Y_D65.
      const SpectralXyzWeights w = xyz_weights(grid);
      const DenseSpectrum d65 = illuminant_spectrum("D65");
      for (int i = 0; i < grid.n; ++i) {
        const float lo = grid.lambda_min_nm + i * grid.bin_width_nm(), hi = lo + grid.bin_width_nm();
        const float d65_bin = float(d65.integral(lo, hi) / grid.bin_width_nm());
        const float scale = d65_bin / float(d65_luminance());
        integration_weights_.push_back(linear_srgb_from_xyz(Vec3(w.x[i], w.y[i], w.z[i]) * scale));
      }
    }
  }
  if (!render_needs_spectral_basis(scene, settings)) return;

  // Lights and world: their SPD, else their premultiplied RGB upsampled as an illuminant.
  auto upsample_emission = [&](Rgb rgb) { return spectrum_from_linear_srgb(rgb, settings.upsampling, SpectrumKind::Illuminant); };
  for (const Light& light : scene.lights()) light_dense_.push_back(light.spectrum() ? *light.spectrum() : upsample_emission(light.rgb()));
  world_dense_ = scene.world_spectrum() ? *scene.world_spectrum() : upsample_emission(scene.world_radiance());

  // The composite representation puts its spikes at the lights' emission lines.
  std::vector<float> spikes;
  if (ss.representation == SpectralRepresentation::Composite) {
    const int lo = int(std::ceil(ss.lambda_min_nm)), hi = int(std::floor(ss.lambda_max_nm));
    for (const DenseSpectrum& d : light_dense_) {
      const std::vector<float> s = detect_spikes(d, {}, lo, hi);
      spikes.insert(spikes.end(), s.begin(), s.end());
    }
    const std::vector<float> w = detect_spikes(world_dense_, {}, lo, hi);
    spikes.insert(spikes.end(), w.begin(), w.end());
    spikes = merge_spike_wavelengths(std::move(spikes));
    // More lines than the basis takes (max_spikes, and the fixed spectral capacity: the basis
    // evaluates 2M + K wavelengths): keep the strongest lines of the lights and the world.
    const int capacity = std::max(0, std::min(ss.max_spikes, kMaxSpectralSamples - 2 * ss.fourier_terms));
    if (int(spikes.size()) > capacity) {
      auto strength = [&](float w) {
        float sum = world_dense_(w);
        for (const DenseSpectrum& d : light_dense_) sum += d(w);
        return sum;
      };
      std::stable_sort(spikes.begin(), spikes.end(), [&](float a, float b) { return strength(a) > strength(b); });
      dropped_spikes_ = int(spikes.size()) - capacity;
      spikes.resize(size_t(capacity));
      std::sort(spikes.begin(), spikes.end());
    }
  }
  basis_ = std::make_unique<SpectralBasis>(ss, std::move(spikes));
  const bool deterministic = !basis_->stochastic();
  // The RGB part reaching a spectral element becomes a spectrum (Dong et al. 2006, Sec. 3). With
  // Jakob–Hanika upsampling it is upsampled per conversion, as an illuminant, the way spectral
  // mode upsamples an RGB light at build time: the same metamer for the same colour, and a
  // smooth one (the linear r Br + g Bg + b Bb below has the primaries' steep edges, which a few
  // bins resolve badly under an oscillating film). Negative RGB and Sun's method (too slow per
  // conversion) use the primaries, upsampled once: exact sums, XYZ(Bc) reproduces each primary.
  converts_rgb_by_sigmoid_ = settings.upsampling == UpsamplingMethod::JakobHanika;
  for (int c = 0; c < 3; ++c) {
    Rgb unit(0.0f);
    unit[c] = 1.0f;
    primary_dense_[c] = upsample_emission(unit);
    smooth_dense_[c] = smooth_rgb_basis(c);
  }
  // Emissive materials: the RGB emission's spectral form, as spectral mode would upsample it.
  for (const Material* m : scene.shading_materials()) {
    material_emission_dense_.push_back(m->emission_rgb.is_black() ? DenseSpectrum() : upsample_emission(m->emission_rgb));
  }
  if (deterministic) {
    for (int c = 0; c < 3; ++c) smooth_coeffs_[c] = basis_->emission_from_dense(smooth_dense_[c]);
    for (const DenseSpectrum& d : material_emission_dense_) material_emission_coeffs_.push_back(basis_->emission_from_dense(d));
    for (const DenseSpectrum& d : light_dense_) light_coeffs_.push_back(basis_->emission_from_dense(d));
    world_coeffs_ = basis_->emission_from_dense(world_dense_);
    for (int c = 0; c < 3; ++c) primary_coeffs_[c] = basis_->emission_from_dense(primary_dense_[c]);
    const std::span<const float> eval = basis_->evaluation_wavelengths();
    const DenseSpectrum& white = srgb_white_emission();
    if (ss.representation == SpectralRepresentation::Sampled) {
      const SampledSpectrum bins = basis_->emission_from_dense(white);  // bin averages
      white_values_.assign(bins.data(), bins.data() + bins.size());
    } else {
      for (float nm : eval) white_values_.push_back(white(nm));
    }
    for (const DenseSpectrum& s : scene.spectra()) {
      reflectance_coeffs_.push_back(basis_->reflectance_from_dense(s));
      emission_coeffs_.push_back(basis_->emission_from_dense(s));
      std::vector<float> values(eval.size());
      for (size_t i = 0; i < eval.size(); ++i) values[i] = s(eval[i]);
      reflectance_values_.push_back(std::move(values));
    }
    const std::vector<double> eval_nm = as_double(eval);
    const bool averaged = ss.representation == SpectralRepresentation::Sampled && ss.film_samples_per_bin > 1;
    const SpectralGrid grid{ss.lambda_min_nm, ss.lambda_max_nm, ss.samples};
    for (const ThinFilm& film : scene.films()) {
      // Bin-averaged film reflectance (a box filter over each bin) where asked: thick films.
      films_at_evaluation_.push_back(averaged ? std::make_unique<PreparedThinFilm>(film, grid, ss.film_samples_per_bin)
                                              : std::make_unique<PreparedThinFilm>(film, eval_nm));
      film_cosine_tables_.push_back(std::make_unique<LazyCosineTable>());
      film_white_responses_.push_back(std::make_unique<LazyWhiteResponse>());
    }
  } else {
    // Hero wavelengths change per sample: the films' indices tabulated at 1 nm over the range.
    for (const ThinFilm& film : scene.films()) {
      films_dense_.push_back(std::make_unique<DenseThinFilm>(film, ss.lambda_min_nm, ss.lambda_max_nm, 1.0));
    }
  }
}

const FilmCosineTable* SpectralScene::film_cosine_table(int id) const {
  if (size_t(id) >= film_cosine_tables_.size()) return nullptr;
  LazyCosineTable& lazy = *film_cosine_tables_[size_t(id)];
  // Every film lobe's evaluation asks (gold bug: ~100,000 times a render); libstdc++'s call_once
  // sets two thread_locals and calls pthread_once even when done (~40 instructions and a
  // __tls_get_addr each), so a made table is read behind an acquire load.
  if (lazy.ready.load(std::memory_order_acquire)) return lazy.table.get();
  std::call_once(lazy.made, [&] {
    auto table = std::make_unique<FilmCosineTable>(film_at_evaluation(id));
    if (table->valid()) lazy.table = std::move(table);
  });
  lazy.ready.store(true, std::memory_order_release);
  return lazy.table.get();
}

const FilmWhiteResponseTable* SpectralScene::film_white_response(int id) const {
  if (size_t(id) >= film_white_responses_.size() || basis_->settings().representation != SpectralRepresentation::Sampled) {
    return nullptr;
  }
  LazyWhiteResponse& lazy = *film_white_responses_[size_t(id)];
  std::call_once(lazy.made, [&] {
    const FilmCosineTable* table = film_cosine_table(id);
    if (!table) return;
    // S_r + S_g + S_b as SpectralSample::smooth_white makes it for a deterministic basis.
    SampledSpectrum white(basis_->size(), 0.0f);
    for (int c = 0; c < 3; ++c) white.add_scaled(smooth_coeffs_[c], 1.0f);
    lazy.table = std::make_unique<FilmWhiteResponseTable>(*table, *basis_, white);
  });
  return lazy.table.get();
}

}  // namespace morpho
