// Colour operations: HSV/HSL round trips, Mix blend modes against their formulas, ramp lookups,
// blackbody and wavelength colours.
#include <gtest/gtest.h>

#include <random>

#include "shading/color_util.h"
#include "shading/op_color.h"
#include "shading/op_ramp.h"
#include "shading/program.h"
#include "shading/svm_math.h"

namespace morpho {
namespace {

int blend(const std::string& name) {
  const OpDef* def = find_shader_op("mix_color");
  for (size_t i = 0; i < def->modes.size(); ++i) {
    if (name == def->modes[i]) return int(i);
  }
  ADD_FAILURE() << name;
  return 0;
}

void expect_vec(Vec3 a, Vec3 b, float tolerance = 1e-6f) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

TEST(ShaderColor, HsvAndHslRoundTrip) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 c(u(rng), u(rng), u(rng));
    expect_vec(svm::hsv_to_rgb(svm::rgb_to_hsv(c)), c, 2e-6f);
    expect_vec(svm::hsl_to_rgb(svm::rgb_to_hsl(c)), c, 2e-6f);
  }
  expect_vec(svm::rgb_to_hsv(Vec3(1, 0, 0)), Vec3(0, 1, 1));
  expect_vec(svm::rgb_to_hsv(Vec3(0, 0.5f, 0)), Vec3(1.0f / 3.0f, 1, 0.5f));
}

TEST(ShaderMix, BlendModesFollowTheirFormulas) {
  const Vec3 a(0.2f, 0.6f, 0.9f), b(0.5f, 0.1f, 0.7f);
  const float t = 0.4f;
  auto mix = [&](const char* mode) { return shader_mix(blend(mode), t, a, b); };
  expect_vec(mix("MIX"), a * (1 - t) + b * t);
  expect_vec(mix("ADD"), a + b * t);
  expect_vec(mix("SUBTRACT"), a - b * t);
  expect_vec(mix("MULTIPLY"), a * (Vec3(1 - t) + b * t));
  expect_vec(mix("SCREEN"), Vec3(1) - (Vec3(1 - t) + (Vec3(1) - b) * t) * (Vec3(1) - a));
  expect_vec(mix("DIFFERENCE"), a * (1 - t) + svm::fabs(a - b) * t);
  expect_vec(mix("DARKEN"), a * (1 - t) + min(a, b) * t);
  expect_vec(mix("LIGHTEN"), a * (1 - t) + max(a, b) * t);
  expect_vec(mix("LINEAR_LIGHT"), a + (b * 2.0f - Vec3(1)) * t);
  expect_vec(mix("DIVIDE"), a * (1 - t) + Vec3(a.x / b.x, a.y / b.y, a.z / b.z) * t);
  expect_vec(shader_mix(blend("DIVIDE"), t, a, Vec3(0, 0, 0)), a);  // divide by zero keeps the colour
  // Overlay per channel: below 0.5 multiply-like, above screen-like.
  const Vec3 o = mix("OVERLAY");
  EXPECT_NEAR(o.x, 0.2f * (1 - t + 2 * t * 0.5f), 1e-6f);
  EXPECT_NEAR(o.z, 1 - (1 - t + 2 * t * (1 - 0.7f)) * (1 - 0.9f), 1e-6f);
  // Value: V of the first colour blended towards the second's, hue and saturation kept.
  const Vec3 v = svm::rgb_to_hsv(mix("VALUE")), ha = svm::rgb_to_hsv(a);
  EXPECT_NEAR(v.x, ha.x, 1e-5f);
  EXPECT_NEAR(v.z, ha.z * (1 - t) + 0.7f * t, 1e-5f);
  // Hue and Color leave a colour alone when the second has no saturation.
  expect_vec(shader_mix(blend("HUE"), t, a, Vec3(0.3f)), a);
  expect_vec(shader_mix(blend("COLOR"), t, a, Vec3(0.3f)), a);
}

TEST(ShaderRamp, ConstantAndLinearLookupsAndExtrapolation) {
  const float table[] = {0.0f, 10.0f, 20.0f};  // 3 entries at 0, 0.5, 1
  float v;
  ramp_lookup(table, 1, 3, 0.25f, true, false, &v);
  EXPECT_FLOAT_EQ(v, 5.0f);
  ramp_lookup(table, 1, 3, 0.25f, false, false, &v);
  EXPECT_FLOAT_EQ(v, 0.0f);  // Constant: the entry below
  ramp_lookup(table, 1, 3, 1.5f, true, false, &v);
  EXPECT_FLOAT_EQ(v, 20.0f);  // clamped
  ramp_lookup(table, 1, 3, 1.5f, true, true, &v);
  EXPECT_FLOAT_EQ(v, 30.0f);  // extrapolated from the last two entries
  ramp_lookup(table, 1, 3, std::nanf(""), true, false, &v);
  EXPECT_TRUE(std::isfinite(v));
}

TEST(ShaderLightColors, BlackbodyAndWavelength) {
  const Vec3 warm = svm::blackbody_rgb(2000.0f), daylight = svm::blackbody_rgb(6500.0f);
  EXPECT_GT(warm.x, warm.z * 3.0f);  // reddish
  EXPECT_NEAR(daylight.x / daylight.y, 1.0f, 0.1f);  // close to white (Rec.709, D65)
  EXPECT_NEAR(daylight.z / daylight.y, 1.0f, 0.15f);
  const Vec3 green = svm::wavelength_rgb(530.0f), none = svm::wavelength_rgb(900.0f);
  EXPECT_GT(green.y, green.x);
  EXPECT_GT(green.y, green.z);
  expect_vec(none, Vec3());
  EXPECT_NEAR(svm::srgb_to_linear(0.5f), 0.21404114f, 1e-6f);
  EXPECT_NEAR(svm::filmic_log_to_linear(0.0f), std::exp2(-12.473931188f), 1e-9f);
}

}  // namespace
}  // namespace morpho
