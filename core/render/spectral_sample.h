// The spectral side of one camera sample: its wavelengths (Hero) and every spectral quantity
// the integrator asks for, in the render's basis. Deterministic bases read SpectralScene's
// precomputed tables; Hero evaluates the dense forms at the sample's wavelengths, once per
// sample and only when a path meets spectral work. One object per thread, reused per sample.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "base/rgb.h"
#include "color/jakob_hanika_cache.h"
#include "color/spectrum_sampled.h"
#include "render/radiance.h"
#include "render/spectral_scene.h"

namespace morpho {

class SpectralSample {
 public:
  explicit SpectralSample(const SpectralScene* scene);  // null or no basis: spectral work is off

  bool active() const { return basis_ != nullptr; }
  // Whether begin() draws wavelengths (Hero); the other bases ignore its u.
  bool draws_wavelengths() const { return stochastic_; }
  const SpectralBasis& basis() const { return *basis_; }
  // Starts a camera sample; u draws the wavelengths (Hero).
  void begin(float u);
  const PathWavelengths* wavelengths() const { return stochastic_ ? &wavelengths_ : nullptr; }
  // Where smooth functions are evaluated for this sample, and how many values that is.
  std::span<const float> evaluation_wavelengths() const;

  const SampledSpectrum& light(size_t l);
  const SampledSpectrum& world();
  const SampledSpectrum& reflectance(int spectrum);  // a material spectrum as a reflectance
  const SampledSpectrum& emission(int spectrum);     // ... and as an emission
  const float* reflectance_values(int spectrum);     // its values at evaluation_wavelengths()
  // Film reflectance at evaluation_wavelengths() for incidence cosine cos_theta, every layer's
  // thickness times thickness_scale (a per-hit Thickness Scale): from the film's cosine table
  // where it has one (fixed wavelengths, thickness_scale 1; within 2e-5 of the kernel), else the
  // exact kernel (Hero wavelengths, a scaled or too thick stack).
  void film_values(int film, float cos_theta, float* out, float thickness_scale = 1.0f);

  // The conversions at each interaction (Dong et al. 2006, section 3). spectral_from_rgb: the
  // Jakob–Hanika illuminant of rgb (SpectralScene::converts_rgb_by_sigmoid), else or for a
  // negative component r Br + g Bg + b Bb.
  SampledSpectrum spectral_from_rgb(Rgb rgb);
  Rgb rgb_from_spectral(const SampledSpectrum& spectral) const;
  // The path integrator's linear conversion of gathered RGB light (color/smooth_rgb_basis.h):
  // out += r S_r + g S_g + b S_b (out empty: starts at zero). Additive, so converting a
  // stochastic sum stays unbiased.
  void add_spectral_from_rgb_linear(Rgb rgb, SampledSpectrum& out);
  // add_spectral_from_rgb_linear(white, empty), S_r + S_g + S_b: what a spectral factor's
  // response to white light is taken against (the light passes' colours, a recorded path
  // factor's throughput estimate). Made once (per
  // sample for Hero, whose wavelengths change) instead of per call: the same floats.
  const SampledSpectrum& smooth_white();
  // The same through another basis, for measuring the choice: the upsampled primaries
  // (primaries = true) or Jakob-Hanika per conversion (not additive).
  void add_spectral_from_rgb(Rgb rgb, SampledSpectrum& out, bool use_primaries);
  // Per-hit upsampling of a reflectance colour (a texture's RGB at a spectral element): the
  // Jakob–Hanika sigmoid of the table's coefficients (cached by exact RGB) at
  // evaluation_wavelengths(), written into storage that stays valid until release_upsampled()
  // (called when a camera sample starts shading: ShadingContext), so every lobe built during one
  // camera sample keeps its values. Spectral work only.
  const float* upsampled_reflectance_values(Rgb rgb);
  // The same colour as the Rgb mode sees a reflectance: the sigmoid at 700, 546.1, 435.8 nm.
  Rgb upsampled_reflectance_rgb_shortcut(Rgb rgb);
  void release_upsampled() { arena_block_ = 0, arena_used_ = 0; }
  const JakobHanikaCache& upsampling_cache() const { return *upsampling_cache_; }
  // The spectral form of a material's RGB emission (Material::id), and of the RGB white.
  const SampledSpectrum& material_emission(int id);
  // All of a radiance as RGB (what an RGB element reflects) or as a spectrum (what a spectral
  // element reflects).
  Rgb rgb_total(const Radiance& radiance) const {
    return radiance.has_spectral() ? radiance.rgb + rgb_from_spectral(radiance.spectral) : radiance.rgb;
  }
  SampledSpectrum spectral_total(const Radiance& radiance) {
    SampledSpectrum s = spectral_from_rgb(radiance.rgb);
    if (radiance.has_spectral()) s += radiance.spectral;
    return s;
  }
  void coefficients_from_values(const float* values, SampledSpectrum& out) const {
    basis_->reflectance_from_values(values, out);
  }

 private:
  // The upsampled primaries at this sample's evaluation wavelengths (coefficients).
  void primaries(const SampledSpectrum* out[3]);
  const SampledSpectrum& cached(std::vector<SampledSpectrum>& cache, std::vector<uint32_t>& stamp, size_t i,
                                const DenseSpectrum& dense);

  const SpectralScene* scene_ = nullptr;
  const SpectralBasis* basis_ = nullptr;
  bool stochastic_ = false;
  PathWavelengths wavelengths_;
  uint32_t generation_ = 1;
  // Hero caches, valid when their stamp equals generation_.
  std::vector<SampledSpectrum> lights_, reflectances_;
  std::vector<uint32_t> light_stamp_, reflectance_stamp_;
  SampledSpectrum world_, primaries_[3], smooth_[3];
  std::vector<SampledSpectrum> material_emission_;
  std::vector<uint32_t> material_emission_stamp_;
  uint32_t smooth_stamp_ = 0;
  SampledSpectrum smooth_white_;
  uint32_t smooth_white_stamp_ = 0;
  float white_[kMaxSpectralSamples];
  // Per-hit upsampled values: blocks that are reused, never moved (pointers into them stay valid).
  std::unique_ptr<JakobHanikaCache> upsampling_cache_ = std::make_unique<JakobHanikaCache>();
  std::vector<std::unique_ptr<float[]>> arena_;
  size_t arena_block_ = 0, arena_used_ = 0;
  float* arena_allocate(size_t n);
  uint32_t world_stamp_ = 0, primaries_stamp_ = 0, white_stamp_ = 0;
};

}  // namespace morpho
