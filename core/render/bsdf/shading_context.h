// What lobes need from the render to produce their values: the sample's spectral side
// (wavelengths, material spectra, films) and the render-wide tables (films reduced to RGB in the
// RGB modes, dispersion tables). One per camera sample and thread; cheap to build.
#pragma once

#include <span>

#include "base/rgb.h"
#include "render/material.h"
#include "render/spectral_sample.h"
#include "render/spectral_scene.h"

namespace morpho {

class ShadingContext {
 public:
  // spectral may be inactive (no spectral work); scene may be null (no films in the scene).
  ShadingContext(SpectralSample& spectral, const SpectralScene* scene)
      : spectral_(spectral), scene_(scene), n_(spectral.active() ? int(spectral.evaluation_wavelengths().size()) : 0) {
    spectral_.release_upsampled();  // a new camera sample: the last one's lobes are gone
  }

  bool spectral_active() const { return spectral_.active(); }
  SpectralSample& spectral() { return spectral_; }
  const SpectralScene* spectral_scene() const { return scene_; }
  int n() const { return n_; }  // evaluation wavelengths of this sample (0 without spectral work)
  std::span<const float> wavelengths() const { return spectral_.evaluation_wavelengths(); }

  // A material spectrum's values at the evaluation wavelengths.
  const float* spectrum_values(int spectrum) { return spectral_.reflectance_values(spectrum); }
  // A per-hit colour upsampled as a reflectance (Tint::per_hit): its values at the evaluation
  // wavelengths, valid for this camera sample; and its Rgb-mode shortcut.
  const float* upsampled_values(Rgb rgb) { return spectral_.upsampled_reflectance_values(rgb); }
  Rgb upsampled_rgb_shortcut(Rgb rgb) { return spectral_.upsampled_reflectance_rgb_shortcut(rgb); }
  // Film reflectance at the evaluation wavelengths for incidence cosine c (n values), its layers'
  // thicknesses times thickness_scale (from the film's cosine table where it has one: 2e-5).
  void film_values(int film, float c, float* out, float thickness_scale = 1.0f) {
    spectral_.film_values(film, c, out, thickness_scale);
  }
  // A film's colour for the Glossy Color pass against cos (render/film_white_response.h), where
  // its film_values come from the film's cosine table (deterministic wavelengths, thickness_scale
  // 1) and the basis is Sampled; else null.
  const FilmWhiteResponseTable* film_white_response(int film, float thickness_scale) const {
    if (!scene_ || n_ == 0 || thickness_scale != 1.0f || spectral_.draws_wavelengths()) return nullptr;
    return scene_->film_white_response(film);
  }
  // A film reduced to RGB (the RGB modes) at incidence cosine c.
  Rgb reduced_film(int film, SpectralReduction reduction, float c, float thickness_scale = 1.0f) const;
  // A cheap estimate of a film's mean reflectance, for choosing between lobes.
  float film_albedo(int film) const { return scene_ ? scene_->film_albedo(film) : 0.5f; }

 private:
  SpectralSample& spectral_;
  const SpectralScene* scene_;
  int n_;
};

}  // namespace morpho
