#include "render/cryptomatte.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace morpho {
namespace {

TEST(Cryptomatte, MurmurHash3MatchesTheReferenceVectors) {
  // MurmurHash3_x86_32 with seed 0 (Appleby's SMHasher; the values other ports publish).
  EXPECT_EQ(murmur_hash3_32(""), 0x00000000u);
  EXPECT_EQ(murmur_hash3_32("", 1), 0x514e28b7u);
  EXPECT_EQ(murmur_hash3_32("", 0xffffffffu), 0x81f16f39u);
  EXPECT_EQ(murmur_hash3_32(std::string_view("\0\0\0\0", 4)), 0x2362f9deu);
  EXPECT_EQ(murmur_hash3_32("hello"), 0x248bfa47u);
  const uint32_t seed = 0x9747b28cu;
  EXPECT_EQ(murmur_hash3_32("a", seed), 0x7fa09ea6u);    // tail of 1
  EXPECT_EQ(murmur_hash3_32("aa", seed), 0x5d211726u);   // tail of 2
  EXPECT_EQ(murmur_hash3_32("aaa", seed), 0x283e0130u);  // tail of 3
  EXPECT_EQ(murmur_hash3_32("aaaa", seed), 0x5a97808au);
  EXPECT_EQ(murmur_hash3_32("Hello, world!", seed), 0x24884cbau);
  EXPECT_EQ(murmur_hash3_32("The quick brown fox jumps over the lazy dog", seed), 0x2fa826cdu);
  // Every tail length (1, 2, 3 bytes after the 4-byte blocks) changes the hash.
  EXPECT_NE(murmur_hash3_32("Cube."), murmur_hash3_32("Cube.0"));
  EXPECT_NE(murmur_hash3_32("Cube.0"), murmur_hash3_32("Cube.00"));
}

uint32_t bits_of(float f) {
  uint32_t b;
  std::memcpy(&b, &f, sizeof(b));
  return b;
}

TEST(Cryptomatte, IdsAreTheHashBitsWithAFiniteNormalExponent) {
  // An ordinary hash keeps all its bits.
  const uint32_t h = 0x3f8a1234u;
  EXPECT_EQ(bits_of(cryptomatte_float_from_hash(h)), h);
  // Exponent 0 (denormal or zero) becomes 1; exponent 255 (Inf/NaN) becomes 254; sign and
  // mantissa stay.
  const float low = cryptomatte_float_from_hash(0x80000005u);
  EXPECT_EQ(bits_of(low), 0x80800005u);
  const float high = cryptomatte_float_from_hash(0x7fffffffu);
  EXPECT_TRUE(std::isfinite(high));
  EXPECT_EQ(bits_of(high), 0x7f7fffffu);
  EXPECT_NE(cryptomatte_id(""), 0.0f);  // no name maps to the empty-slot id
}

TEST(Cryptomatte, ManifestIsSortedEscapedJsonOfHexHashes) {
  const std::string m = cryptomatte_manifest({"b\"q", "a", "a"});
  char hex[9];
  std::snprintf(hex, sizeof(hex), "%08x", murmur_hash3_32("a"));
  EXPECT_EQ(m.substr(0, 16), std::string("{\"a\":\"") + hex + "\",");
  EXPECT_NE(m.find("\"b\\\"q\":"), std::string::npos);
  EXPECT_EQ(cryptomatte_manifest({}), "{}");
  // The metadata key: first 7 hex digits of the layer name's hash.
  std::snprintf(hex, sizeof(hex), "%08x", murmur_hash3_32("ViewLayer.CryptoObject"));
  EXPECT_EQ(cryptomatte_metadata_prefix("ViewLayer.CryptoObject"), "cryptomatte/" + std::string(hex).substr(0, 7) + "/");
}

TEST(Cryptomatte, RanksByCoverageAndDropsIdsBeyondTheSlots) {
  float pass0[4] = {}, pass1[4] = {};  // three ranks over two passes
  CryptomattePixel pixel;
  pixel.level[0] = pass0;
  pixel.level[1] = pass1;
  pixel.ranks = 3;
  const float a = cryptomatte_id("A"), b = cryptomatte_id("B"), c = cryptomatte_id("C"), d = cryptomatte_id("D");
  cryptomatte_add(pixel, a, 1.0f);
  cryptomatte_add(pixel, b, 1.0f);
  cryptomatte_add(pixel, b, 1.0f);
  cryptomatte_add(pixel, c, 1.0f);
  cryptomatte_add(pixel, c, 1.0f);
  cryptomatte_add(pixel, c, 1.0f);
  cryptomatte_add(pixel, d, 5.0f);  // no rank left: dropped, the others keep their weights
  cryptomatte_sort(pixel);
  EXPECT_EQ(pass0[0], c);
  EXPECT_EQ(pass0[1], 3.0f);
  EXPECT_EQ(pass0[2], b);
  EXPECT_EQ(pass0[3], 2.0f);
  EXPECT_EQ(pass1[0], a);
  EXPECT_EQ(pass1[1], 1.0f);
  EXPECT_EQ(pass1[2], 0.0f);  // the fourth rank of the pass pair stays empty
}

}  // namespace
}  // namespace morpho
