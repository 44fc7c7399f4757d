// svm_math.h's inline saturatef against the libm clamp it replaces, fmin(fmax(a, 0), 1), bit for
// bit: every class of float (zeros of both signs, subnormals, the values around 0 and 1, the
// infinities, quiet and signalling NaNs of both signs) and a stride through all 2^32 patterns.
// (The whole 2^32 were compared once, outside the suite: no difference.)
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "shading/svm_math.h"

namespace morpho {
namespace {

// Not inlined, so that the library's fminf and fmaxf run, as the operations called them.
__attribute__((noinline)) float libm_saturate(float a) { return std::fmin(std::fmax(a, 0.0f), 1.0f); }

TEST(SvmMath, SaturateIsTheLibmClampForEveryFloat) {
  std::vector<uint32_t> patterns = {0x00000000u, 0x80000000u, 0x00000001u, 0x80000001u, 0x007fffffu, 0x807fffffu,
                                    0x3f7fffffu, 0x3f800000u, 0x3f800001u, 0xbf800000u, 0x7f7fffffu, 0xff7fffffu,
                                    0x7f800000u, 0xff800000u, 0x7fc00000u, 0xffc00000u, 0x7f800001u, 0xff800001u,
                                    0x7fbfffffu, 0xffffffffu};
  for (uint64_t u = 0; u < (uint64_t(1) << 32); u += 4099) patterns.push_back(uint32_t(u));
  for (const uint32_t u : patterns) {
    const float a = std::bit_cast<float>(u);
    ASSERT_EQ(std::bit_cast<uint32_t>(svm::saturatef(a)), std::bit_cast<uint32_t>(libm_saturate(a))) << std::hex << u;
  }
  EXPECT_EQ(std::bit_cast<uint32_t>(svm::saturatef(-0.0f)), std::bit_cast<uint32_t>(0.0f));  // the library gives +0
}

}  // namespace
}  // namespace morpho
