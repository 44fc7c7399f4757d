// What every image lookup does around its texel reads, shared by the OIIO plugin's ImageTable
// (shading/image_table.cpp) and the core's held images (shading/held_image.h), so that both give
// the same bits: the number that picks the MIP level, and the step from the filtered texel to
// the RGBA a shader reads (Cycles 3.4's channel layouts, alpha and colour decode:
// kernel/svm/image.h, scene/image.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "shading/color_util.h"
#include "shading/image_table.h"

namespace morpho::image_lookup {

// The uniform number in [0, 1) that picks a lookup's MIP level (TextureOpt::rnd): a hash of the
// lookup's coordinates, so it needs no sampler and repeats for the same point (renders are
// deterministic); the samples of a pixel hit different points, so their choices are independent.
inline float stochastic_mip_choice(float s, float t) {
  uint32_t bs, bt;
  std::memcpy(&bs, &s, sizeof bs);
  std::memcpy(&bt, &t, sizeof bt);
  uint32_t h = bs * 0x9E3779B1u ^ (bt + 0x7F4A7C15u) * 0x85EBCA77u;
  h ^= h >> 15, h *= 0x2C1B3C6Du, h ^= h >> 12, h *= 0x297A2D39u, h ^= h >> 15;  // Wang/murmur-style finaliser
  return float(h >> 8) * (1.0f / 16777216.0f);
}

// The sRGB decode of a looked-up colour (after filtering, so not of 8-bit values: no 256-entry
// table): from 0.04045 to 1 its power segment ((c + 0.055) / 1.055)^2.4 linearly interpolated
// between 4096 nodes, within 2.3e-8 of powf there (|f''| <= 3.02, error <= h^2 / 8 |f''|); below,
// the linear segment, above 1 (HDR sRGB) powf itself, as svm::srgb_to_linear. A lookup ran three
// powf (2.6 % of the textured room's CPU time at 64 spp, perf).
class SrgbDecode {
 public:
  static constexpr int kIntervals = 4096;
  static const SrgbDecode& get() {
    static const SrgbDecode table;
    return table;
  }
  float operator()(float c) const {
    if (!(c >= 0.04045f && c <= 1.0f)) return svm::srgb_to_linear(c);
    return power_segment(c);
  }
  // The three colour channels of a lookup: one range test for all three (no branch per channel),
  // then each channel as operator() gives it.
  void decode_rgb(float rgb[3]) const {
    const bool in = (rgb[0] >= 0.04045f) & (rgb[0] <= 1.0f) & (rgb[1] >= 0.04045f) & (rgb[1] <= 1.0f) & (rgb[2] >= 0.04045f) &
                    (rgb[2] <= 1.0f);
    if (in) [[likely]] {
      for (int c = 0; c < 3; ++c) rgb[c] = power_segment(rgb[c]);
    } else {
      for (int c = 0; c < 3; ++c) rgb[c] = (*this)(rgb[c]);
    }
  }

 private:
  // Node i's value and the step to node i + 1's (that float difference, as the interpolation
  // took it: one load instead of two and a subtraction). c = 1 lands on node kIntervals with
  // fraction 0: its value is node kIntervals - 1's plus its step, what the last interval gave
  // at fraction 1 (1 * step is step), so no clamp of the index is needed.
  struct Node {
    float value, step;
  };
  float power_segment(float c) const {  // c in [0.04045, 1]
    const float x = c * float(kIntervals);
    const int i = int(x);
    const float f = x - float(i);
    return nodes_[i].value + f * nodes_[i].step;
  }
  SrgbDecode() {
    float power[kIntervals + 1];
    for (int i = 0; i <= kIntervals; ++i) power[i] = float(std::pow((double(i) / kIntervals + 0.055) / 1.055, 2.4));
    for (int i = 0; i < kIntervals; ++i) nodes_[i] = {power[i], power[i + 1] - power[i]};
    nodes_[kIntervals] = {nodes_[kIntervals - 1].value + nodes_[kIntervals - 1].step, 0.0f};
  }
  Node nodes_[kIntervals + 1];
};

// How an image's filtered texels become a shader's RGBA.
struct TexelMeaning {
  int channels = 4;
  ImageColorSpace colorspace = ImageColorSpace::Srgb;
  ImageAlpha alpha = ImageAlpha::Straight;
  bool associated = true;  // premultiplied when read: the Alpha output may unassociate it
};

// `texel`: the filtered channels at OIIO's (s, t) (t = 0 the top row); `rgba`: what the lookup
// returns: Cycles' channel layouts (grey, grey + alpha, RGB, RGBA), Clip's transparent outside,
// non-finite texels as 0 (Cycles zeroes them when loading), the alpha settings, the colour decode.
inline void rgba_from_texel(const float texel[4], const TexelMeaning& m, float s, float t, const TextureLookup& at,
                            float rgba[4]) {
  switch (m.channels) {
    case 1: rgba[0] = rgba[1] = rgba[2] = texel[0], rgba[3] = 1.0f; break;
    case 2: rgba[0] = rgba[1] = rgba[2] = texel[0], rgba[3] = texel[1]; break;
    case 3: rgba[0] = texel[0], rgba[1] = texel[1], rgba[2] = texel[2], rgba[3] = 1.0f; break;
    default: std::copy_n(texel, 4, rgba); break;
  }
  if (at.extension == TextureExtension::Clip && (s < 0.0f || s > 1.0f || t < 0.0f || t > 1.0f)) rgba[3] = 0.0f;
  if (!(std::isfinite(rgba[0]) && std::isfinite(rgba[1]) && std::isfinite(rgba[2]) && std::isfinite(rgba[3]))) {
    std::fill_n(rgba, 4, 0.0f);
    return;
  }
  if (m.alpha == ImageAlpha::None) rgba[3] = 1.0f;
  const float a = rgba[3];
  if (at.unassociate_alpha && m.associated && a != 1.0f && a != 0.0f) {
    for (int c = 0; c < 3; ++c) rgba[c] /= a;
  }
  if (m.colorspace == ImageColorSpace::Srgb) {
    SrgbDecode::get().decode_rgb(rgba);
  } else if (m.colorspace == ImageColorSpace::FilmicLog) {
    for (int c = 0; c < 3; ++c) rgba[c] = svm::filmic_log_to_linear(rgba[c]);
  }
}

}  // namespace morpho::image_lookup
