// The radiance carried by every ray and accumulated in every pixel.
// Dong et al. 2006 (section 3): a colour is an RGB part plus a spectral part; arithmetic keeps
// the two apart, and the final pixel is RGB part + RGB(spectral part). The spectral part holds
// coefficients in the render's SpectralBasis; size 0 means "no spectral part", so purely RGB
// paths never touch spectral storage. This header is the one seam where the colour
// representation lives.
#pragma once

#include "base/rgb.h"
#include "color/spectrum_sampled.h"

namespace morpho {

struct Radiance {
  Rgb rgb;                    // the RGB part
  SampledSpectrum spectral;   // the spectral part (coefficients), or empty

  bool has_spectral() const { return spectral.size() > 0; }
  void add_spectral(const SampledSpectrum& s, float scale = 1.0f) {
    if (s.size() == 0) return;
    spectral.add_scaled_from_empty(s, scale);
  }
  Radiance& operator+=(const Radiance& o) {
    rgb += o.rgb;
    add_spectral(o.spectral);
    return *this;
  }
  // Scales both parts: what an achromatic (grey) element does to the light it reflects.
  void add_scaled(const Radiance& o, float s) {
    rgb += o.rgb * s;
    add_spectral(o.spectral, s);
  }
  bool is_finite() const { return rgb.is_finite() && !spectral.has_nonfinite(); }
};

}  // namespace morpho
