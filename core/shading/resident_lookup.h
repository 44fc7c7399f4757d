#pragma once

// The direct reads of an image's MIP levels held in memory (shading/image_table.cpp,
// ImageTable::read_resident) with OpenImageIO 2.4's own arithmetic: its texel wrap, the probes of
// its filtered lookup, and its closest / bilinear / B-spline bicubic reads, so that a held level
// gives OIIO's values (within 2e-6: ImageTable.LookupsFromResidentMipLevelsGiveOiiosValuesAtEveryScale).
// The OIIO plugin (libmorpho_oiio.so) includes it, and the core's held images (shading/held_image.cpp:
// the same reads of levels a farm tile was given, without the plugin); it needs OIIO's headers only
// (fmath's inline functions), not its library.

#include <OpenImageIO/fmath.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "shading/image_table.h"

// Hidden: the plugin exports its functions, and a call to an exported template instance goes through
// the PLT (read_level per probe); these are only the plugin's own.
namespace morpho::resident_lookup {
#pragma GCC visibility push(hidden)

// TextureOpt's defaults that the level choice below depends on (anisotropic, conservative_filter).
inline constexpr float kOiioMaxAnisotropy = 32.0f;

// OpenImageIO's texel wrap (texturesys.cpp wrap_black / wrap_clamp / wrap_periodic): false where
// the texel is outside and black.
inline bool wrap_texel(int& x, int width, TextureExtension e) {
  switch (e) {
    case TextureExtension::Extend: x = std::clamp(x, 0, width - 1); return true;
    case TextureExtension::Clip: return x >= 0 && x < width;
    default:
      if (unsigned(x) >= unsigned(width)) {  // inside: as is (no integer division per texel)
        // A power-of-two side (every level of a power-of-two image): the same remainder in
        // [0, width) as below, two's complement making it right for negative x too, without
        // the integer division (a UV map repeating its image wraps every read: two divisions
        // of ~20 cycles' latency per bilinear read of the textured room's floor).
        if ((width & (width - 1)) == 0) {
          x &= width - 1;
        } else {
          x %= width;
          if (x < 0) x += width;
        }
      }
      return true;
  }
}

// OIIO's uchar2float, float(v) * (1 / 255), for each of the 256 values: a load instead of a
// conversion and a multiplication per texel channel (12 per bilinear RGB read), the same floats
// (the table is that product, computed with the same float rounding).
inline constexpr std::array<float, 256> kUcharToFloat = [] {
  std::array<float, 256> table{};
  for (int i = 0; i < 256; ++i) table[size_t(i)] = float(i) * (1.0f / 255.0f);
  return table;
}();

template <class T>
float texel_value(T v) {
  if constexpr (std::is_same_v<T, uint8_t>) return kUcharToFloat[v];
  else return v;
}

inline float clamp_like_oiio(float x, float lo, float hi) { return x >= lo ? (x <= hi ? x : hi) : lo; }  // NaN: lo
inline float safe_sqrt(float x) { return x >= 0.0f ? std::sqrt(x) : 0.0f; }

// The probes of OpenImageIO 2.4's filtered lookup (TextureSystemImpl::texture_lookup with
// TextureOpt's defaults: anisotropic 32, conservative filter, no blur, width 1, and the stochastic
// MIP choice, not the stochastic anisotropy) for the derivatives (dsdx, dtdx, dsdy, dtdy) and the
// random number rnd: one MIP level, and `count` points along the footprint's major axis,
// (s + pos[i] ds, t + pos[i] dt) with weights summing to 1 (one point at (s, t) unless the
// footprint is stretched: aspect >= 1.5). The steps and their float / double arithmetic are OIIO's
// (adjust_width, ellipse_axes, anisotropic_aspect, compute_miplevels, compute_ellipse_sampling,
// with its fast_atan2 and fast_exp), so that the choice agrees at level boundaries; min_side(m) is
// level m's smaller side, largest_side level 0's larger one.
struct OiioProbes {
  static constexpr int kMax = 64;  // int(2 x 32 - 1) probes at most
  int level = 0, count = 1;
  float ds = 0.0f, dt = 0.0f;
  float pos[kMax], weight[kMax];
};

template <class MinSide>
[[gnu::always_inline]] inline void oiio_probes(float dsdx, float dtdx, float dsdy, float dtdy, float rnd, int levels, int largest_side, MinSide min_side,
                 OiioProbes& out) {
  // Degenerate derivatives become a tiny footprint.
  constexpr float eps = 1.0e-8f, eps2 = eps * eps;
  const float dxlen2 = dsdx * dsdx + dtdx * dtdx, dylen2 = dsdy * dsdy + dtdy * dtdy;
  if (dxlen2 < eps2) {
    if (dylen2 < eps2) {
      dsdx = eps, dsdy = 0.0f, dtdx = 0.0f, dtdy = eps;
    } else {
      const float scale = eps / std::sqrt(dylen2);
      dsdx = dtdy * scale, dtdx = -dsdy * scale;
    }
  } else if (dylen2 < eps2) {
    const float scale = eps / std::sqrt(dxlen2);
    dsdy = -dtdx * scale, dtdy = dsdx * scale;
  }
  // The footprint ellipse's axes (full pixel-to-pixel lengths) and the major axis' angle.
  const float dsdx2 = dsdx * dsdx, dtdx2 = dtdx * dtdx, dsdy2 = dsdy * dsdy, dtdy2 = dtdy * dtdy;
  const double a = dtdx2 + dtdy2, b = -2.0 * (dsdx * dtdx + dsdy * dtdy), c = dsdx2 + dsdy2;
  const double root = std::sqrt((a - c) * (a - c) + b * b);  // OIIO's hypot, within an ulp of a double
  float major = std::min(safe_sqrt(float((a + c + root) * 0.5)), 1000.0f);
  float minor = std::min(safe_sqrt(float((a + c - root) * 0.5)), 1000.0f);
  float aspect = clamp_like_oiio(major / minor, 1.0f, 1.0e6f);
  if (aspect > kOiioMaxAnisotropy) {  // the conservative filter widens the minor axis
    aspect = kOiioMaxAnisotropy;
    major = 0.5f * (major + minor * kOiioMaxAnisotropy);
    minor = major / kOiioMaxAnisotropy;
  }
  // The level where the minor axis is about a texel; between two, one of them with its trilinear
  // weight as probability.
  out.level = levels - 1;
  // The scan for the first level at most a texel wide starts past a level k known to be wider: a
  // level's smaller side never exceeds its predecessor's and a float product keeps that order, so
  // every level before k is wider too and the scan from k + 1 stops where the scan from 0 stops
  // (bit for bit the same choice). k is one below the exponent of minor x level 0's side (each
  // level about halves it): ~2 levels tested instead of ~6 (the textured room's floor reads its
  // levels 2-7); when k is not wider (an odd pyramid), the scan starts at 0.
  int first = 0;
  if (const float x = minor * float(min_side(0)); x >= 4.0f) {  // false for NaN
    uint32_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    const int k = std::min(int(bits >> 23) - 128, levels - 1);  // floor(log2 x) - 1 (x >= 4: normal or inf)
    if (k >= 1 && !(minor * float(min_side(k)) <= 1.0f)) first = k + 1;
  }
  for (int m = first; m < levels; ++m) {
    const float width = minor * float(min_side(m));
    if (width <= 1.0f) {
      const float blend = clamp_like_oiio(2.0f * width - 1.0f, 0.0f, 1.0f);
      if (m == 0) {
        out.level = 0;
        // Magnified: a degenerate minor axis does not make the major one a line of probes.
        if (minor * float(largest_side) < 0.5f) {
          aspect = clamp_like_oiio(major * float(largest_side) * 2.0f, 1.0f, kOiioMaxAnisotropy);
        }
      } else {
        out.level = rnd >= blend ? m - 1 : m;
      }
      break;
    }
  }
  // Probes along the major axis (at its angle theta), Gaussian-weighted beyond two.
  out.count = std::min(std::max(1, int(2.0f * aspect - 1.0f)), OiioProbes::kMax);
  if (out.count == 1) {
    out.pos[0] = 0.0f, out.weight[0] = 1.0f;
    out.ds = out.dt = 0.0f;
    return;
  }
  const float theta = OIIO::fast_atan2(float(b), float(a - c)) * 0.5f + float(M_PI_2);
  float tmajor, smajor;
  OIIO::sincos(theta, &tmajor, &smajor);
  const float ll = 2.0f * (major - minor);
  out.ds = smajor * ll * 0.5f, out.dt = tmajor * ll * 0.5f;  // OIIO's half-axis scaling
  if (out.count == 2) {
    out.pos[0] = -0.5f, out.pos[1] = 0.5f;
    out.weight[0] = out.weight[1] = 0.5f;
  } else {
    const float inv = 1.0f / float(out.count), scale = major / ll;
    float sum = 0.0f;
    for (int i = 0; i < out.count; ++i) {
      const float sp = 2.0f * (float(i) + 0.5f) * inv - 1.0f, x = sp * scale;
      out.pos[i] = sp;
      out.weight[i] = OIIO::fast_exp(-2.0f * x * x);
      sum += out.weight[i];
    }
    for (int i = 0; i < out.count; ++i) out.weight[i] /= sum;
  }
}

// Where a level's texels are: Texels::texel<kChannels>(x, y) points at texel (x, y) (inside the
// level, already wrapped) for the reads below; texel_if(in, x, y) at it when `in`, else at texels
// whose values are read but not used. A level held whole is one array, rows top-down.
template <class T>
struct LevelTexels {
  using Value = T;
  static constexpr bool kContiguous = true;  // rows of `width` texels one after another
  const T* texels;
  int width;
  template <int kChannels>
  const T* texel(int x, int y) const {
    return texels + (size_t(y) * size_t(width) + size_t(x)) * size_t(kChannels);
  }
  // Texel (x, y) if `in`, else some texel of the level (read, then not used: no branch).
  template <int kChannels>
  const T* texel_if(bool in, int x, int y) const {
    return texel<kChannels>(in ? x : 0, in ? y : 0);
  }
};

// Reads of one level as OpenImageIO's sample_closest / sample_bilinear / sample_bicubic make them
// for one probe of weight 1: texel centres at (i + 0.5) / width, OIIO's wrap of each texel, texels
// outside a Clip (black) image zero; bilerp = lerp(lerp(t00, t01, fs), lerp(t10, t11, fs), ft),
// the cubic one OIIO's uniform B-spline as lerps (Ruijters et al. 2008, as texturesys.cpp).
// Each read is instantiated per channel count (kChannels, 1..4), so that its channel loops unroll;
// the arithmetic per channel is the same. `src` gives the texels (LevelTexels, or the tiles of
// shading/tile_cache.h), so that both give the same values for the same texels.
template <int kChannels, class Texels>
[[gnu::always_inline]] inline void read_closest(Texels& src, int width, int height, float s, float t, TextureExtension e, float out[4]) {
  constexpr int channels = kChannels;
  int x = int(std::floor(s * float(width))), y = int(std::floor(t * float(height)));
  if (!(wrap_texel(x, width, e) && wrap_texel(y, height, e))) return;
  const auto* p = src.template texel<channels>(x, y);
  for (int c = 0; c < channels; ++c) out[c] = texel_value(p[c]);
}

template <int kChannels, class Texels>
[[gnu::always_inline]] inline void read_bilinear(Texels& src, int width, int height, float s, float t, TextureExtension e, float out[4]) {
  constexpr int channels = kChannels;
  const float x = s * float(width) - 0.5f, y = t * float(height) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float ax = x - fx, ay = y - fy;
  int x0 = int(fx), x1 = x0 + 1, y0 = int(fy), y1 = y0 + 1;
  if constexpr (Texels::kContiguous) {
    // The 2 x 2 texels inside the level (almost every read): Repeat's first texel wrapped once per
    // axis (its neighbour is the next texel unless it is the last), no wrap in the other modes;
    // the four are two pairs of neighbours in two rows, with the same products and sums as below.
    int xa = x0, ya = y0;
    if (e == TextureExtension::Repeat) wrap_texel(xa, width, e), wrap_texel(ya, height, e);
    if (unsigned(xa) < unsigned(width - 1) && unsigned(ya) < unsigned(height - 1)) {
      const auto* p00 = src.template texel<channels>(xa, ya);
      const auto* p10 = p00 + size_t(width) * size_t(channels);
      for (int c = 0; c < channels; ++c) {
        const float r0 = (1.0f - ax) * texel_value(p00[c]) + ax * texel_value(p00[channels + c]);
        const float r1 = (1.0f - ax) * texel_value(p10[c]) + ax * texel_value(p10[channels + c]);
        out[c] = (1.0f - ay) * r0 + ay * r1;
      }
      return;
    }
  }
  const bool in_x0 = wrap_texel(x0, width, e), in_x1 = wrap_texel(x1, width, e);
  const bool in_y0 = wrap_texel(y0, height, e), in_y1 = wrap_texel(y1, height, e);
  float row0[4] = {0, 0, 0, 0}, row1[4] = {0, 0, 0, 0};
  auto row = [&](int yy, float* acc) {
    const auto* p0 = src.template texel_if<channels>(in_x0, x0, yy);
    const auto* p1 = src.template texel_if<channels>(in_x1, x1, yy);
    for (int c = 0; c < channels; ++c) {
      acc[c] = (in_x0 ? (1.0f - ax) * texel_value(p0[c]) : 0.0f) + (in_x1 ? ax * texel_value(p1[c]) : 0.0f);
    }
  };
  if (in_y0) row(y0, row0);
  if (in_y1) row(y1, row1);
  for (int c = 0; c < channels; ++c) out[c] = (1.0f - ay) * row0[c] + ay * row1[c];
}

inline float lerp_like_oiio(float a, float b, float x) { return a * (1.0f - x) + b * x; }

// The uniform cubic B-spline's weights of the 4 texels around a fraction f, then the two lerp
// parameters (h) of each pair and the lerp between the pairs (g): OIIO's evalBSplineWeights.
inline void bspline_lerps(float f, float& h0, float& h1, float& g1) {
  const float of = 1.0f - f;
  const float w0 = 0.0f + (1.0f / 6.0f) * of * of * of;
  const float w1 = (2.0f / 3.0f) + (-0.5f) * f * f * (2.0f - f);
  const float w2 = (2.0f / 3.0f) + (-0.5f) * of * of * (2.0f - of);
  const float w3 = 0.0f + (1.0f / 6.0f) * f * f * f;
  const float g0 = w0 + w1;
  g1 = w2 + w3;
  h0 = w1 / g0;
  h1 = w3 / g1;
}

// The B-spline's lerps over 4 x 4 texels (rows j, columns i, channels): texturesys.cpp's order.
template <int kChannels>
[[gnu::always_inline]] inline void bicubic_from_texels(const float (&v)[4][4][kChannels], float h0x, float h1x, float g1x, float h0y, float h1y, float g1y,
                         float out[4]) {
  for (int c = 0; c < kChannels; ++c) {
    float col[4];
    for (int j = 0; j < 4; ++j) {
      col[j] = lerp_like_oiio(lerp_like_oiio(v[j][0][c], v[j][1][c], h0x), lerp_like_oiio(v[j][2][c], v[j][3][c], h1x), g1x);
    }
    out[c] = lerp_like_oiio(lerp_like_oiio(col[0], col[1], h0y), lerp_like_oiio(col[2], col[3], h1y), g1y);
  }
}

template <int kChannels, class Texels>
[[gnu::always_inline]] inline void read_bicubic(Texels& src, int width, int height, float s, float t, TextureExtension e, float out[4]) {
  constexpr int channels = kChannels;
  const float x = s * float(width) - 0.5f, y = t * float(height) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const int sx = int(fx), sy = int(fy);
  float h0x, h1x, g1x, h0y, h1y, g1y;
  bspline_lerps(x - fx, h0x, h1x, g1x);
  bspline_lerps(y - fy, h0y, h1y, g1y);
  if constexpr (Texels::kContiguous) {
    // Inside the level (Repeat's texel wrapped once per axis, as for the bilinear read): four runs
    // of 4 neighbours, the same values as below.
    int xa = sx, ya = sy;
    if (e == TextureExtension::Repeat) wrap_texel(xa, width, e), wrap_texel(ya, height, e);
    if (xa >= 1 && xa + 2 < width && ya >= 1 && ya + 2 < height) {
      // Each row's lerps as soon as its 4 texels are read (bicubic_from_texels' operations, in
      // its order): the 4 x 4 texels never go through memory (their 48 stores and loads were a
      // fifth of the read's instructions, callgrind of the textured room's Cubic walls).
      const auto* row = src.template texel<channels>(xa - 1, ya - 1);
      float col[4][channels];
      for (int j = 0; j < 4; ++j, row += size_t(width) * size_t(channels)) {
        for (int c = 0; c < channels; ++c) {
          col[j][c] = lerp_like_oiio(lerp_like_oiio(texel_value(row[c]), texel_value(row[channels + c]), h0x),
                                     lerp_like_oiio(texel_value(row[2 * channels + c]), texel_value(row[3 * channels + c]), h1x), g1x);
        }
      }
      for (int c = 0; c < channels; ++c) {
        out[c] = lerp_like_oiio(lerp_like_oiio(col[0][c], col[1][c], h0y), lerp_like_oiio(col[2][c], col[3][c], h1y), g1y);
      }
      return;
    }
  }
  // The 4 x 4 texels once (rows j, columns i, channels), then each channel's lerps.
  float v[4][4][channels];
  int xs[4], ys[4];
  bool xin[4], yin[4];
  for (int k = 0; k < 4; ++k) {
    xs[k] = sx - 1 + k, ys[k] = sy - 1 + k;
    xin[k] = wrap_texel(xs[k], width, e);
    yin[k] = wrap_texel(ys[k], height, e);
  }
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      const bool in = xin[i] && yin[j];
      const auto* p = src.template texel_if<channels>(in, xs[i], ys[j]);
      for (int c = 0; c < channels; ++c) v[j][i][c] = in ? texel_value(p[c]) : 0.0f;
    }
  }
  bicubic_from_texels<channels>(v, h0x, h1x, g1x, h0y, h1y, g1y, out);
}

template <int kChannels, class Texels>
void read_level_with(Texels& src, int width, int height, float s, float t, const TextureLookup& at, float out[4]) {
  switch (at.interpolation) {
    case TextureInterpolation::Closest: read_closest<kChannels>(src, width, height, s, t, at.extension, out); break;
    case TextureInterpolation::Cubic: read_bicubic<kChannels>(src, width, height, s, t, at.extension, out); break;
    default: read_bilinear<kChannels>(src, width, height, s, t, at.extension, out); break;
  }
}

// A level held whole (texels rows top-down, `channels` per texel).
template <class T>
void read_level(const T* texels, int width, int height, int channels, float s, float t, const TextureLookup& at, float out[4]) {
  LevelTexels<T> src{texels, width};
  switch (channels) {
    case 1: read_level_with<1>(src, width, height, s, t, at, out); break;
    case 2: read_level_with<2>(src, width, height, s, t, at, out); break;
    case 3: read_level_with<3>(src, width, height, s, t, at, out); break;
    default: read_level_with<4>(src, width, height, s, t, at, out); break;
  }
}

// OIIO's probes of the footprint `at` over a MIP pyramid whose level m is levels[m] (its width and
// height), as ImageTable::read_resident and lookup_held both choose them.
// Inlined, as the hand-written call it replaced was (out of line it cost ~3 % of a textured render).
template <class Levels>
[[gnu::always_inline]] inline void oiio_probes_of(const Levels& levels, const TextureLookup& at, float rnd, OiioProbes& probes) {
  oiio_probes(at.dudx, -at.dvdx, at.dudy, -at.dvdy, rnd, int(levels.size()), std::max(levels[0].width, levels[0].height),
              [&](int m) { return std::min(levels[size_t(m)].width, levels[size_t(m)].height); }, probes);
}

// The probes' weighted sum, OIIO's order: read_probe(s_i, t_i, value) reads the probe's texel of
// `channels` values into value, or returns false where it cannot (the sum is then incomplete).
template <class ReadProbe>
[[gnu::always_inline]] inline bool add_probes(const OiioProbes& probes, float s, float t, int channels, ReadProbe&& read_probe,
                                              float texel[4]) {
  if (probes.count == 1) {
    // One probe (an isotropic footprint: almost every lookup), at (s + 0 * 0, t + 0 * 0) with weight
    // 1: the loop's sum with its multiplications by 0 and 1 left out (exact: x + 0 * 0 reads the
    // texels of x, 1 * v is v).
    float value[4] = {0, 0, 0, 0};
    if (!read_probe(s, t, value)) return false;
    for (int c = 0; c < channels; ++c) texel[c] += value[c];
    return true;
  }
  for (int i = 0; i < probes.count; ++i) {
    float value[4] = {0, 0, 0, 0};
    if (!read_probe(s + probes.pos[i] * probes.ds, t + probes.pos[i] * probes.dt, value)) return false;
    for (int c = 0; c < channels; ++c) texel[c] += probes.weight[i] * value[c];
  }
  return true;
}

// A level held whole, 8-bit or float texels (the other pointer unused).
inline void read_held_level(const uint8_t* texels_u8, const float* texels_f32, bool levels_u8, int width, int height,
                            int channels, float s, float t, const TextureLookup& at, float out[4]) {
  if (levels_u8) {
    read_level(texels_u8, width, height, channels, s, t, at, out);
  } else {
    read_level(texels_f32, width, height, channels, s, t, at, out);
  }
}

#pragma GCC visibility pop
}  // namespace morpho::resident_lookup
