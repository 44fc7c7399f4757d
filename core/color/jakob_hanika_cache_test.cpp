#include "color/jakob_hanika_cache.h"

#include <gtest/gtest.h>

#include <bit>

namespace morpho {
namespace {

bool same_bits(const SigmoidPolynomial& a, const SigmoidPolynomial& b) {
  return std::bit_cast<uint32_t>(a.c0) == std::bit_cast<uint32_t>(b.c0) &&
         std::bit_cast<uint32_t>(a.c1) == std::bit_cast<uint32_t>(b.c1) &&
         std::bit_cast<uint32_t>(a.c2) == std::bit_cast<uint32_t>(b.c2);
}

// Colours that differ only in their last mantissa bits, as filtered texels do.
Rgb nearby(int i) {
  return {std::bit_cast<float>(std::bit_cast<uint32_t>(0.31f) + uint32_t(i % 7)),
          std::bit_cast<float>(std::bit_cast<uint32_t>(0.62f) + uint32_t(i % 5)), 0.05f + 0.9f * float(i % 97) / 97.0f};
}

TEST(JakobHanikaCache, ReturnsExactlyTheTableLookupOnMissesAndHits) {
  JakobHanikaCache cache;
  const JakobHanikaTable& table = JakobHanikaTable::srgb();
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < 3000; ++i) {
      const Rgb rgb = nearby(i);
      ASSERT_TRUE(same_bits(cache.coefficients(rgb), table.lookup(rgb))) << i << " pass " << pass;
    }
  }
  EXPECT_GT(cache.hits(), 0u);
  EXPECT_GT(cache.misses(), 0u);
}

TEST(JakobHanikaCache, TheSameColourAgainIsAHitAndAnotherColourIsNot) {
  JakobHanikaCache cache;
  const Rgb a(0.8f, 0.2f, 0.1f);
  const Rgb b(0.8f, 0.2f, std::bit_cast<float>(std::bit_cast<uint32_t>(0.1f) + 1u));  // one ulp away
  cache.coefficients(a);
  cache.coefficients(a);
  EXPECT_EQ(cache.hits(), 1u);
  EXPECT_TRUE(same_bits(cache.coefficients(b), JakobHanikaTable::srgb().lookup(b)));
  EXPECT_EQ(cache.hits(), 1u);
  EXPECT_EQ(cache.misses(), 2u);
}

TEST(JakobHanikaCache, NonFiniteColoursGiveTheTablesSanitisedCoefficients) {
  JakobHanikaCache cache;
  const Rgb nan(std::nanf(""), 0.5f, 0.25f);
  EXPECT_TRUE(same_bits(cache.coefficients(nan), JakobHanikaTable::srgb().lookup(nan)));
  EXPECT_TRUE(same_bits(cache.coefficients(nan), JakobHanikaTable::srgb().lookup(nan)));
}

}  // namespace
}  // namespace morpho
