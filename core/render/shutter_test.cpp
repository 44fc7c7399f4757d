#include "render/shutter.h"

#include <gtest/gtest.h>

#include <cmath>

#include "base/error.h"

namespace morpho {
namespace {

// The fraction of shutter times in [a, b) over a fine uniform grid of samples.
double fraction_between(const Shutter& shutter, float a, float b) {
  const int n = 100000;
  int count = 0;
  for (int i = 0; i < n; ++i) {
    const float t = shutter.time((i + 0.5f) / n);
    count += t >= a && t < b;
  }
  return double(count) / n;
}

TEST(Shutter, FlatCurveSpreadsTimeUniformlyOverTheShutter) {
  const Shutter shutter;
  float previous = -1.0f;
  for (int i = 0; i <= 1000; ++i) {
    const float u = i / 1000.0f, t = shutter.time(u);
    EXPECT_GE(t, previous);  // monotonic
    // Cycles' table: inverse CDF at cell centres, so the ends sit half a cell inside.
    EXPECT_NEAR(t, u, 0.007f);
    previous = t;
  }
  EXPECT_NEAR(fraction_between(shutter, 0.25f, 0.75f), 0.5, 0.005);
  std::vector<float> flat(256, 0.7f);  // scale does not matter
  EXPECT_NEAR(Shutter(flat).time(0.3f), shutter.time(0.3f), 1e-6f);
}

TEST(Shutter, TimeDensityFollowsTheCurve) {
  // A triangular curve peaking at the middle of the shutter: 3/4 of the exposure falls within
  // [1/4, 3/4]; with a ramp up, 3/4 falls in the second half.
  std::vector<float> triangle(256), ramp(256);
  for (int i = 0; i < 256; ++i) {
    const float x = i / 255.0f;
    triangle[i] = 1.0f - std::abs(2.0f * x - 1.0f);
    ramp[i] = x;
  }
  EXPECT_NEAR(fraction_between(Shutter(triangle), 0.25f, 0.75f), 0.75, 0.01);
  EXPECT_NEAR(fraction_between(Shutter(ramp), 0.5f, 1.01f), 0.75, 0.01);
  EXPECT_NEAR(fraction_between(Shutter(), 0.5f, 1.01f), 0.5, 0.01);  // the test can tell them apart
}

TEST(Shutter, RejectsCurvesThatNeverOpen) {
  EXPECT_THROW(Shutter(std::vector<float>(256, 0.0f)), InputError);
  std::vector<float> negative(256, 1.0f);
  negative[10] = -1.0f;
  EXPECT_THROW(Shutter{negative}, InputError);
}

}  // namespace
}  // namespace morpho
