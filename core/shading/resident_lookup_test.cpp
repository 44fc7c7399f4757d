// The direct reads of MIP levels (shading/resident_lookup.h): the paths for texels inside a level
// (bilinear's 2 x 2, bicubic's 4 x 4, read without OIIO's wrap) give the wrapped path's values bit
// for bit, and 8-bit texels convert as OIIO's uchar2float.
#include "shading/resident_lookup.h"

#include <gtest/gtest.h>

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
}

TEST(ResidentLookup, EightBitTexelsAreOiiosUcharToFloat) {
  for (int v = 0; v < 256; ++v) {
    const float oiio = float(v) * (1.0f / 255.0f);  // OpenImageIO's uchar2float
    EXPECT_EQ(bits(texel_value(uint8_t(v))), bits(oiio)) << v;
  }
  EXPECT_EQ(texel_value(uint8_t(255)), 1.0f);
}

}  // namespace
}  // namespace morpho
