// What every BSDF lobe shares (pbrt-v4 base/bxdf.h, with Morpho's hybrid colour): flags that
// classify its scattering (diffuse / glossy / specular x reflection / transmission), the domain of
// its colour, and the value type a lobe returns.
//
// A lobe's colour lives in one DOMAIN (Dong et al. 2006, Sec. 3):
//   Rgb      - converts the light it scatters to RGB (an RGB element);
//   Grey     - the same factor in every channel and at every wavelength: scales both parts of the
//              hybrid colour without converting them;
//   Spectral - values at the sample's evaluation wavelengths: converts the light it scatters to a
//              spectrum (a spectral element).
// Lobes work in the local shading frame (+Z the shading normal, wo.z > 0) and return
// f(wo, wi) |cos theta_i| ("f_cos"), split by domain in a BsdfValue.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "base/math.h"
#include "base/rgb.h"
#include "color/spectrum_sampled.h"

namespace morpho {

enum LobeFlags : uint8_t {
  kLobeReflection = 1u << 0,
  kLobeTransmission = 1u << 1,
  kLobeDiffuse = 1u << 2,
  kLobeGlossy = 1u << 3,
  kLobeSpecular = 1u << 4,  // a delta distribution: sampled, never evaluated
};

enum class LobeDomain : uint8_t { Rgb, Grey, Spectral };

// f_cos or a sample weight, split by domain. Only the first `n` spectral values are used (the
// sample's evaluation wavelengths); the spectral array is written only once something spectral
// is added, so RGB paths never touch it.
struct BsdfValue {
  Rgb rgb;
  float grey = 0.0f;
  bool has_spectral = false;
  int n = 0;
  float spectral[kMaxSpectralSamples];

  void clear() {
    rgb = Rgb();
    grey = 0.0f;
    has_spectral = false;
  }
  void add_rgb(Rgb v) { rgb += v; }
  void add_grey(float v) { grey += v; }
  // spectral += values * scale (values null means 1 at every wavelength).
  void add_spectral(const float* values, float scale, int count) {
    if (!has_spectral) {
      n = count;
      std::fill_n(spectral, count, 0.0f);
      has_spectral = true;
    }
    // a * b + c, not std::fma: without -mfma that is a libm call per element (color/kernels.h).
    if (values) {
      for (int i = 0; i < count; ++i) spectral[i] += values[i] * scale;
    } else {
      for (int i = 0; i < count; ++i) spectral[i] += scale;
    }
  }
  void add(const BsdfValue& o) {
    rgb += o.rgb;
    grey += o.grey;
    if (o.has_spectral) add_spectral(o.spectral, 1.0f, o.n);
  }
  void scale(float s) {
    rgb *= s;
    grey *= s;
    if (has_spectral)
      for (int i = 0; i < n; ++i) spectral[i] *= s;
  }
  bool is_black() const {
    if (!rgb.is_black() || grey != 0.0f) return false;
    if (has_spectral)
      for (int i = 0; i < n; ++i)
        if (spectral[i] != 0.0f) return false;
    return true;
  }
  bool is_finite() const {
    if (!rgb.is_finite() || !std::isfinite(grey)) return false;
    if (has_spectral)
      for (int i = 0; i < n; ++i)
        if (!std::isfinite(spectral[i])) return false;
    return true;
  }
  float spectral_average() const {
    if (!has_spectral || n == 0) return 0.0f;
    float s = 0.0f;
    for (int i = 0; i < n; ++i) s += spectral[i];
    return s / float(n);
  }
  // A rough magnitude for Russian roulette and lobe selection: the mean over every domain.
  float average() const { return (rgb.r + rgb.g + rgb.b) / 3.0f + grey + spectral_average(); }
};

// An element's colour resolved at the shading point: an RGB triple (Rgb or Grey domain, grey
// when r == g == b) or spectral values at the evaluation wavelengths; `scale` is the element's
// weight (applied after any Fresnel term).
struct LobeTint {
  LobeDomain domain = LobeDomain::Grey;
  Rgb rgb{1.0f, 1.0f, 1.0f};
  const float* values = nullptr;  // Spectral: n values
  int n = 0;
  float scale = 1.0f;

  // Adds `shape * tint` (f_cos of a lobe without Fresnel) to `out`.
  void add_to(BsdfValue& out, float shape) const {
    switch (domain) {
      case LobeDomain::Rgb: out.add_rgb(rgb * (shape * scale)); break;
      case LobeDomain::Grey: out.add_grey(rgb.g * (shape * scale)); break;
      case LobeDomain::Spectral: out.add_spectral(values, shape * scale, n); break;
    }
  }
  float average() const {
    if (domain != LobeDomain::Spectral) return scale * (rgb.r + rgb.g + rgb.b) / 3.0f;
    if (!values || n == 0) return scale;
    float s = 0.0f;
    for (int i = 0; i < n; ++i) s += values[i];
    return scale * s / float(n);
  }
};

// One sampled direction of a lobe. For a specular (delta) event `pdf` is the discrete
// probability of the event and `f_cos` its value, so that f_cos / pdf is the weight in both cases.
struct LobeSample {
  Vec3 wi;
  float pdf = 0.0f;
  uint8_t flags = 0;  // the sampled event: reflection or transmission, diffuse / glossy / specular
};

}  // namespace morpho
