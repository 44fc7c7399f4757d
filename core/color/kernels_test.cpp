#include "color/kernels.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

namespace morpho {
namespace {

// dot3's summation order written out lane by lane: lane j sums v[i + j] w[i + j] over the full
// blocks of 8, the tail is summed on its own, then the lanes are added to it in order.
Vec3 dot3_in_lane_order(const float* v, const float* wx, const float* wy, const float* wz, int n) {
  float lx[8] = {}, ly[8] = {}, lz[8] = {};
  const int blocks = n / 8 * 8;
  for (int i = 0; i < blocks; i += 8)
    for (int j = 0; j < 8; ++j) {
      lx[j] = lx[j] + v[i + j] * wx[i + j];
      ly[j] = ly[j] + v[i + j] * wy[i + j];
      lz[j] = lz[j] + v[i + j] * wz[i + j];
    }
  Vec3 sum;
  for (int i = blocks; i < n; ++i) sum += Vec3(v[i] * wx[i], v[i] * wy[i], v[i] * wz[i]);
  for (int j = 0; j < 8; ++j) sum += Vec3(lx[j], ly[j], lz[j]);
  return sum;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Kernels, Dot3KeepsItsLaneOrderBitForBitAndIsTheDotProduct) {
  // Combined, the pinned renders and every spectral pass rely on dot3's exact floats: the SSE2
  // lanes must give what the portable loop gives, for every length (blocks and tails).
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> value(-2.0f, 3.0f);
  for (int n = 0; n <= 41; ++n) {
    std::vector<float> v(size_t(n) + 1), wx(v.size()), wy(v.size()), wz(v.size());
    for (size_t i = 0; i < v.size(); ++i) {
      v[i] = value(rng) * 1e3f;  // magnitudes apart, so a different order rounds differently
      wx[i] = value(rng);
      wy[i] = value(rng) * 1e-3f;
      wz[i] = value(rng);
    }
    const Vec3 got = dot3(v.data(), wx.data(), wy.data(), wz.data(), n);
    const Vec3 want = dot3_in_lane_order(v.data(), wx.data(), wy.data(), wz.data(), n);
    EXPECT_TRUE(same_bits(got.x, want.x) && same_bits(got.y, want.y) && same_bits(got.z, want.z)) << "n = " << n;
    double x = 0.0;
    for (int i = 0; i < n; ++i) x += double(v[size_t(i)]) * wx[size_t(i)];
    EXPECT_NEAR(got.x, x, 1e-3 * (1.0 + std::abs(x)) + 1e-2) << "n = " << n;
  }
}

}  // namespace
}  // namespace morpho
