#pragma once

// A lookup of a held image specialised for its kind: texel type, channel count (3 or 4), sRGB or
// not, interpolation and extension (Repeat / Extend) fixed at compile time, chosen once per image
// when its levels are held (ImageTable::update_residency) instead of tested at every lookup. The
// general lookup (shading/image_table.cpp lookup_tile, read_resident, image_lookup_finish.h
// rgba_from_texel) pays for every kind on every call: UDIM, handle, tiled / held / OIIO paths,
// four channel layouts, Clip, alpha, three colour spaces, finiteness (callgrind, the textured
// room: ImageTable::lookup's own 456 instructions a lookup, one straight path). The steps and
// their float arithmetic are the general path's (the same functions of resident_lookup.h, the same
// order), so the bits are the same: ImageTable.KindLookupsGiveTheGeneralLookupsBits.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "shading/image_lookup_finish.h"
#include "shading/resident_lookup.h"

namespace morpho::resident_lookup {
#pragma GCC visibility push(hidden)

// One held level's read of one probe, its interpolation and extension fixed.
template <class T, int kChannels, TextureInterpolation kInterp, TextureExtension kExt>
[[gnu::always_inline]] inline void read_kind(const T* texels, int width, int height, float s, float t, float out[4]) {
  LevelTexels<T> src{texels, width};
  if constexpr (kInterp == TextureInterpolation::Closest) read_closest<kChannels>(src, width, height, s, t, kExt, out);
  else if constexpr (kInterp == TextureInterpolation::Cubic) read_bicubic<kChannels>(src, width, height, s, t, kExt, out);
  else read_bilinear<kChannels>(src, width, height, s, t, kExt, out);
}

// rgba_from_texel for a kind: 3 or 4 channels, never Clip (so no transparent outside), sRGB or a
// colour space without a decode (Linear, Non-Color). 8-bit texels skip the finiteness test: every
// value is in [0, 1] and every weight (bilinear, B-spline, the probes' Gaussian ones) is finite, so
// their sums are finite and the general test never fires (it is made before the unassociation,
// whose division may overflow on either path alike).
template <bool kU8, int kChannels, bool kSrgb>
[[gnu::always_inline]] inline void rgba_of_kind(const float texel[4], const image_lookup::TexelMeaning& m, const TextureLookup& at,
                                                float rgba[4]) {
  static_assert(kChannels == 3 || kChannels == 4);
  rgba[0] = texel[0], rgba[1] = texel[1], rgba[2] = texel[2];
  rgba[3] = kChannels == 4 ? texel[3] : 1.0f;
  if constexpr (!kU8) {
    if (!(std::isfinite(rgba[0]) && std::isfinite(rgba[1]) && std::isfinite(rgba[2]) && std::isfinite(rgba[3]))) {
      std::fill_n(rgba, 4, 0.0f);
      return;
    }
  }
  if constexpr (kChannels == 4) {  // 3 channels: alpha is 1, which neither setting changes
    if (m.alpha == ImageAlpha::None) rgba[3] = 1.0f;
    const float a = rgba[3];
    if (at.unassociate_alpha && m.associated && a != 1.0f && a != 0.0f) {
      for (int c = 0; c < 3; ++c) rgba[c] /= a;
    }
  }
  if constexpr (kSrgb) {
    image_lookup::SrgbDecode::get().decode_rgb(rgba);
  }
}

#pragma GCC visibility pop
}  // namespace morpho::resident_lookup
