#include "render/sample_stream.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numeric>

namespace morpho {
namespace {

// The stream's values as the formulas define them, hashed afresh on every read (the stream
// keeps each pixel's permutation and rotation per dimension instead: same values, bit for bit).
uint32_t reference_permuted_index(uint64_t h, uint32_t index, uint32_t count) {
  if (count <= 1) return index;
  const bool power_of_two = (count & (count - 1)) == 0;
  const auto modulo = [&](uint64_t x) { return power_of_two ? x & (count - 1) : x % count; };
  uint64_t a = modulo(mix_bits(h)) | 1u;
  if (!power_of_two)
    while (std::gcd(a, uint64_t(count)) != 1) a += 2;
  return uint32_t(modulo(uint64_t(index) * a + (h >> 20)));
}

Vec2 reference_get(uint64_t seed, uint32_t index, uint32_t count, uint32_t dimension) {
  const uint64_t h = mix_bits(seed ^ (uint64_t(dimension + 1) * 0x9e3779b97f4a7c15ull));
  const float rx = float(h >> 40) * 0x1p-24f, ry = float((h >> 8) & 0xffffffu) * 0x1p-24f;
  const uint32_t i = dimension == kFilmDimension ? index : reference_permuted_index(h, index, count);
  constexpr double g = 1.32471795724474602596;
  const double x = rx + (i + 1) * (1.0 / g), y = ry + (i + 1) * (1.0 / (g * g));
  return {float(x - std::floor(x)), float(y - std::floor(y))};
}

float reference_get_1d(uint64_t seed, uint32_t index, uint32_t count, uint32_t dimension) {
  const uint64_t h = mix_bits(seed ^ (uint64_t(dimension + 1) * 0xd1b54a32d192ed03ull));
  const double v = double(h >> 40) * 0x1p-24 + (reference_permuted_index(h, index, count) + 1) * 0.6180339887498949;
  return float(v - std::floor(v));
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(SampleStream, KeptScramblesGiveTheFormulasValuesBitForBitAcrossPixelsCountsAndDimensions) {
  // Dimensions inside and beyond the kept range, the transparent and camera ranges included.
  const uint32_t dimensions[] = {kFilmDimension, 1, 2, 5, 31, 62, SampleStream::kCachedDimensions - 1,
                                 SampleStream::kCachedDimensions, 200, transparent_dimension(3), kLensDimension,
                                 kTimeDimension, kWavelengthDimension};
  SampleStream stream;
  int reads = 0;
  // One stream for everything, as the tile loop reuses one per packet lane: the pixel changes
  // after its samples, the count between renders (1, powers of two and others).
  for (uint32_t count : {1u, 2u, 7u, 8u, 12u, 64u, 100u}) {
    for (uint64_t pixel = 0; pixel < 6; ++pixel) {
      const uint64_t seed = pixel_seed(3u, int32_t(pixel % 2), pixel * 977u);
      stream.set_pixel(seed, count);
      for (uint32_t index = 0; index < count; ++index) {
        stream.sample_index = index;
        for (uint32_t d : dimensions) {
          const Vec2 expected = reference_get(seed, index, count, d), got = stream.get(d);
          ASSERT_TRUE(same_bits(got.x, expected.x) && same_bits(got.y, expected.y))
              << "2D dimension " << d << " count " << count << " pixel " << pixel << " sample " << index;
          ASSERT_TRUE(same_bits(stream.get_1d(d), reference_get_1d(seed, index, count, d)))
              << "1D dimension " << d << " count " << count << " pixel " << pixel << " sample " << index;
          reads += 2;
        }
      }
    }
  }
  EXPECT_GT(reads, 10000);
}

TEST(SampleStream, ANewPixelOrCountBetweenTwoReadsOfOneSampleForgetsTheKeptScrambles) {
  SampleStream stream;
  stream.set_pixel(11, 16);
  stream.sample_index = 5;
  (void)stream.get(path_dimension(0, PathDimension::LightPoint));
  (void)stream.get_1d(path_dimension(0, PathDimension::LightSelect));
  stream.set_pixel(12, 16);  // same index, another pixel
  EXPECT_TRUE(same_bits(stream.get_1d(path_dimension(0, PathDimension::LightSelect)),
                        reference_get_1d(12, 5, 16, path_dimension(0, PathDimension::LightSelect))));
  stream.set_pixel(12, 32);  // same pixel, another count: another multiplier
  const Vec2 got = stream.get(path_dimension(0, PathDimension::LightPoint));
  const Vec2 expected = reference_get(12, 5, 32, path_dimension(0, PathDimension::LightPoint));
  EXPECT_TRUE(same_bits(got.x, expected.x) && same_bits(got.y, expected.y));
}

TEST(SampleStream, FractionOfANonNegativeDoubleIsXMinusFloor) {
  for (double x : {0.0, 0.25, 0.9999999999, 1.0, 1.5, 12345.678, 4294967296.75, 9.0e15 + 0.5}) {
    EXPECT_EQ(fraction_of_non_negative(x), x - std::floor(x)) << x;
  }
}

}  // namespace
}  // namespace morpho
