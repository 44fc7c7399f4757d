// The spectral representation of one render: how the spectral part of the hybrid colour is
// stored (Dong et al. 2006 leave the choice open; we offer three, chosen per render):
//   Sampled   - N uniform bins over [lambda_min, lambda_max]: values at the bin centres for
//               reflectances, bin averages for lights; deterministic.
//   Hero      - N wavelengths drawn per camera sample (Wilkie et al. 2014, with pbrt-v4's visible
//               importance pdf and stratified companions); unbiased and noisy.
//   Composite - Sun et al.'s composite model: M cosine-series coefficients of a smooth background
//               plus K spikes at the scene's emission lines (color/spectrum_composite.h).
// Every spectral value (radiance, reflectance) is a SampledSpectrum of coefficients in this
// basis; the integrator multiplies and converts them only through this class.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "base/math.h"
#include "color/spectrum_dense.h"
#include "color/spectrum_sampled.h"

namespace morpho {

class CompositeBasis;

// Auto is resolved before a render starts (render/spectral_auto.h) into one of the others.
enum class SpectralRepresentation { Sampled, Hero, Composite, Auto };

struct SpectralSettings {
  SpectralRepresentation representation = SpectralRepresentation::Sampled;
  int samples = 16;        // Sampled: bins; Hero: wavelengths per camera sample
  int fourier_terms = 8;   // Composite: background coefficients M
  int max_spikes = 16;     // Composite: spikes K at most
  float lambda_min_nm = 380.0f;
  float lambda_max_nm = 780.0f;
  // Sampled: film reflectance averaged over this many wavelengths per bin (a box filter that
  // keeps thick films from aliasing); 1 evaluates at the bin centre.
  int film_samples_per_bin = 1;
  float auto_tolerance = 0.5f;  // Auto: the largest CIEDE2000 error it accepts
};

inline constexpr int kMaxHeroWavelengths = 64;

// The wavelengths of one camera sample (Hero only).
struct PathWavelengths {
  int n = 0;
  float lambda_nm[kMaxHeroWavelengths];
  float weight[kMaxHeroWavelengths];  // 1 / (n * pdf(lambda_i)): the Monte Carlo weight of each
};

class SpectralBasis {
 public:
  // spike_wavelengths_nm: emission lines of the scene's lights (Composite only).
  explicit SpectralBasis(const SpectralSettings& settings, std::vector<float> spike_wavelengths_nm = {});
  ~SpectralBasis();
  SpectralBasis(const SpectralBasis&) = delete;
  SpectralBasis& operator=(const SpectralBasis&) = delete;

  const SpectralSettings& settings() const { return settings_; }
  SpectralRepresentation representation() const { return settings_.representation; }
  bool stochastic() const { return settings_.representation == SpectralRepresentation::Hero; }
  int size() const { return size_; }  // floats per spectral value

  // Deterministic bases: where a smooth function (reflectance, film) is evaluated to build its
  // coefficients. Hero: empty (the wavelengths are per camera sample).
  std::span<const float> evaluation_wavelengths() const { return evaluation_wavelengths_; }
  // Coefficients of a smooth function from its values at the evaluation wavelengths (or, for
  // Hero, at the path's wavelengths): identity except for Composite (projection).
  void reflectance_from_values(const float* values, SampledSpectrum& out) const;
  // Deterministic bases only: a reflectance and an emission spectrum in coefficients.
  SampledSpectrum reflectance_from_dense(const DenseSpectrum& reflectance) const;
  SampledSpectrum emission_from_dense(const DenseSpectrum& emission) const;

  // acc += scale * (radiance x reflectance), the basis's product (elementwise, or Sun's
  // truncated coefficient product for Composite); an empty acc starts at zero.
  void add_product(SampledSpectrum& acc, const SampledSpectrum& radiance, const SampledSpectrum& reflectance,
                   float scale) const;
  // CIE 1931 XYZ of a radiance (XYZ = integral S cmf dl); `wavelengths` is required for Hero.
  Vec3 xyz(const SampledSpectrum& radiance, const PathWavelengths* wavelengths) const;

  // Makes a radiance non-negative (Composite backgrounds can ring below zero; the other bases
  // never go negative) and returns the energy this added, value * nm, for the stats.
  float clamp_nonnegative(SampledSpectrum& radiance) const;
  // Whether clamp_nonnegative can change anything (Composite only): the other bases' radiances
  // need no clamped copy.
  bool can_go_negative() const { return composite_ != nullptr; }
  // Composite only: the spike wavelengths in use (empty otherwise).
  std::vector<float> spike_wavelengths_nm() const;

  // Hero only: the wavelengths of a camera sample from one uniform number u in [0, 1): the
  // offset of every wavelength inside its 1/N stratum of the visible-importance distribution.
  void sample_wavelengths(float u, PathWavelengths& out) const;

  // The intermediate spectral image: floats stored per pixel (film_size), how a radiance sample
  // adds to a pixel, and the spectral radiance at each of film_wavelengths_nm() (one value per
  // output channel; Composite stores coefficients but outputs 5 nm channels) from a pixel's
  // floats.
  int film_size() const { return film_size_; }
  const std::vector<float>& film_wavelengths_nm() const { return film_wavelengths_; }
  void splat(const SampledSpectrum& radiance, const PathWavelengths* wavelengths, float* pixel) const;
  void film_values(const float* pixel, float* values_at_film_wavelengths) const;

 private:
  SpectralSettings settings_;
  int size_ = 0;
  std::vector<float> evaluation_wavelengths_;
  SpectralGrid grid_;                  // Sampled bins; Hero film buckets
  SpectralXyzWeights grid_weights_;    // Sampled only
  std::unique_ptr<CompositeBasis> composite_;
  int film_size_ = 0;
  std::vector<float> film_wavelengths_;
};

}  // namespace morpho
