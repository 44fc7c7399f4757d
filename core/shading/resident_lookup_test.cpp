// The direct reads of MIP levels (shading/resident_lookup.h): the paths for texels inside a level
// (bilinear's 2 x 2, bicubic's 4 x 4, read without OIIO's wrap) give the wrapped path's values bit for bit, 8-bit texels convert as OIIO's uchar2float, a power-of-two side wraps as OIIO's remainder,
// and the level choice's shortened scan picks the level of OIIO's full scan.
#include "shading/resident_lookup.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace morpho {
namespace {

using namespace resident_lookup;

// The same texels through an accessor the reads do not treat as contiguous: always the wrapped path.
template <class T>
struct WrappedTexels : LevelTexels<T> {
  static constexpr bool kContiguous = false;
};

uint32_t bits(float x) {
  uint32_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

template <int kChannels, class T>
void expect_both_paths_agree(const std::vector<T>& texels, int width, int height) {
  int inside = 0, reads = 0;
  for (TextureInterpolation interpolation : {TextureInterpolation::Linear, TextureInterpolation::Cubic}) {
    for (TextureExtension extension : {TextureExtension::Repeat, TextureExtension::Extend, TextureExtension::Clip}) {
      TextureLookup at;
      at.interpolation = interpolation;
      at.extension = extension;
      for (int i = 0; i <= 97; ++i) {
        for (int j = 0; j <= 89; ++j) {
          // From a third of the level outside to a third beyond, off the texel grid; Repeat also
          // tiles away (the textured room's floor repeats its image 10 times).
          const float tiles = extension == TextureExtension::Repeat ? 7.0f : 1.0f;
          const float s = tiles * (-0.33f + 1.66f * float(i) / 97.0f), t = tiles * (-0.31f + 1.62f * float(j) / 89.0f);
          LevelTexels<T> fast{texels.data(), width};
          WrappedTexels<T> wrapped{{texels.data(), width}};
          float a[4] = {0, 0, 0, 0}, b[4] = {0, 0, 0, 0};
          read_level_with<kChannels>(fast, width, height, s, t, at, a);
          read_level_with<kChannels>(wrapped, width, height, s, t, at, b);
          for (int c = 0; c < kChannels; ++c) {
            ASSERT_EQ(bits(a[c]), bits(b[c])) << "s " << s << " t " << t << " channel " << c << " extension " << int(extension)
                                              << " interpolation " << int(interpolation) << " level " << width << " x " << height;
          }
          const float x = s * float(width), y = t * float(height);
          const bool repeat = extension == TextureExtension::Repeat;
          inside += (repeat || (x > 2.5f && x < float(width) - 2.5f && y > 2.5f && y < float(height) - 2.5f));
          ++reads;
        }
      }
    }
  }
  if (width >= 8 && height >= 8) {
    EXPECT_GT(inside, reads / 20);  // the inside paths were taken (~10 % of the reads)
  }
}

TEST(ResidentLookup, ReadsInsideALevelGiveTheWrappedReadsValuesBitForBit) {
  std::vector<uint8_t> rgb(size_t(13 * 9 * 3));
  for (size_t k = 0; k < rgb.size(); ++k) rgb[k] = uint8_t((k * 97 + 31) % 256);
  expect_both_paths_agree<3>(rgb, 13, 9);
  expect_both_paths_agree<3>(std::vector<uint8_t>(rgb.begin(), rgb.begin() + 2 * 2 * 3), 2, 2);
  expect_both_paths_agree<3>(std::vector<uint8_t>(rgb.begin(), rgb.begin() + 4 * 3 * 3), 4, 3);
  std::vector<float> grey(size_t(11 * 10));
  for (size_t k = 0; k < grey.size(); ++k) grey[k] = 0.37f * float(k % 7) - 0.9f + 1e-3f * float(k);
  expect_both_paths_agree<1>(grey, 11, 10);
  std::vector<float> rgba(size_t(9 * 12 * 4));
  for (size_t k = 0; k < rgba.size(); ++k) rgba[k] = float((k * 13) % 29) / 7.0f;
  expect_both_paths_agree<4>(rgba, 9, 12);
  expect_both_paths_agree<4>(std::vector<float>(rgba.begin(), rgba.begin() + 1 * 5 * 4), 1, 5);
  // 8-bit RGB and RGBA (the textured room's images) inside a level and wrapped.
  std::vector<uint8_t> rgba8(size_t(16 * 8 * 4));
  for (size_t k = 0; k < rgba8.size(); ++k) rgba8[k] = uint8_t((k * 53 + 7) % 256);
  expect_both_paths_agree<4>(rgba8, 16, 8);
  expect_both_paths_agree<3>(std::vector<uint8_t>(rgba8.begin(), rgba8.begin() + 16 * 8 * 3), 16, 8);
}

TEST(ResidentLookup, EightBitTexelsAreOiiosUcharToFloat) {
  for (int v = 0; v < 256; ++v) {
    const float oiio = float(v) * (1.0f / 255.0f);  // OpenImageIO's uchar2float
    EXPECT_EQ(bits(texel_value(uint8_t(v))), bits(oiio)) << v;
  }
  EXPECT_EQ(texel_value(uint8_t(255)), 1.0f);
}

TEST(ResidentLookup, RepeatWrapOfAPowerOfTwoSideIsTheRemainderInsideTheLevel) {
  // The power-of-two wrap (a mask) against OIIO's wrap_periodic (remainder, then + width if negative).
  for (int width : {1, 2, 4, 8, 64, 1024, 4096, 3, 5, 12, 1000}) {
    for (int x = -3 * width - 5; x <= 3 * width + 5; ++x) {
      int wrapped = x;
      ASSERT_TRUE(wrap_texel(wrapped, width, TextureExtension::Repeat));
      const int expected = ((x % width) + width) % width;
      ASSERT_EQ(wrapped, expected) << "x " << x << " width " << width;
    }
  }
}

// OIIO's level choice as texture_lookup scans it, from level 0, for an isotropic footprint of
// minor axis d (dsdx = dtdy = d: the ellipse's minor axis is sqrtf(d * d) = d).
int level_scanned_from_zero(float d, float rnd, const std::vector<int>& sides) {
  for (int m = 0; m < int(sides.size()); ++m) {
    const float width = d * float(sides[size_t(m)]);
    if (width <= 1.0f) {
      const float blend = clamp_like_oiio(2.0f * width - 1.0f, 0.0f, 1.0f);
      return m == 0 ? 0 : (rnd >= blend ? m - 1 : m);
    }
  }
  return int(sides.size()) - 1;
}

TEST(ResidentLookup, TheLevelScanStartedPastAWiderLevelPicksTheLevelTheFullScanPicks) {
  // A power-of-two pyramid, an odd one (sides rounded down), one whose sides do not halve (the
  // start's test fails there and the scan starts at 0), and a single level.
  std::vector<std::vector<int>> pyramids = {{}, {1000, 500, 250, 125, 62, 31, 15, 7, 3, 1}, {64, 64, 64, 63, 40, 40, 2, 1}, {37}};
  for (int side = 4096; side >= 1; side /= 2) pyramids[0].push_back(side);
  uint32_t state = 12345u;
  auto uniform = [&] {
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) * (1.0f / 16777216.0f);
  };
  int tested = 0, started_late = 0;
  for (const std::vector<int>& sides : pyramids) {
    auto min_side = [&](int m) { return sides[size_t(m)]; };
    for (int i = 0; i < 20000; ++i) {
      // Footprints from 1/8 texel of level 0 to 4 x the image, with the level boundaries hit exactly too.
      float d = std::exp2(-12.0f - 3.0f + 17.0f * uniform()) * 1.001f;
      if (i % 4 == 0) d = 1.0f / float(sides[size_t(i / 4) % sides.size()]);
      if (i % 4 == 1) d = 0.5f / float(sides[size_t(i / 4) % sides.size()]);
      const float rnd = uniform();
      OiioProbes probes;
      oiio_probes(d, 0.0f, 0.0f, d, rnd, int(sides.size()), sides[0], min_side, probes);
      ASSERT_EQ(probes.count, 1);
      ASSERT_EQ(probes.level, level_scanned_from_zero(d, rnd, sides)) << "d " << d << " rnd " << rnd << " level 0 side " << sides[0];
      ++tested;
      started_late += d * float(sides[0]) >= 8.0f;
    }
  }
  EXPECT_GT(started_late, tested / 4);  // most lookups started the scan past level 1
}

}  // namespace
}  // namespace morpho
