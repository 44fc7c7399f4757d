#include "render/light.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "render/sampling.h"

namespace morpho {
namespace {

Transform at(Vec3 p) {
  Transform t;
  t.m[0][3] = p.x;
  t.m[1][3] = p.y;
  t.m[2][3] = p.z;
  return t;
}

// Irradiance on a surface with normal n at p, estimated with n samples of the light.
float irradiance(const Light& light, Vec3 p, Vec3 n, int count = 1 << 16) {
  Pcg32 rng(7, 1);
  double sum = 0.0;
  for (int i = 0; i < count; ++i) {
    LightSample s;
    if (light.sample(p, rng.next_2d(), s)) sum += s.weight * std::max(0.0f, dot(s.wi, n));
  }
  return float(sum / count) * light.rgb().g;
}

TEST(Light, PointFallsOffWithTheInverseSquare) {
  LightDesc d;
  d.type = LightType::Point;
  d.energy = 100.0f;
  d.world_from_light = at({0, 0, 2});
  Light light(d);
  const float e2 = irradiance(light, {0, 0, 0}, {0, 0, 1}, 1);
  EXPECT_NEAR(e2, 100.0f / (4.0f * kPi * 4.0f), 1e-5f);
  d.world_from_light = at({0, 0, 4});
  EXPECT_NEAR(irradiance(Light(d), {0, 0, 0}, {0, 0, 1}, 1), e2 / 4.0f, 1e-6f);
  // Off axis: cos(theta) / r^2
  const float e_off = irradiance(light, {2, 0, 0}, {0, 0, 1}, 1);
  EXPECT_NEAR(e_off, 100.0f / (4.0f * kPi) * (2.0f / std::sqrt(8.0f)) / 8.0f, 1e-5f);
}

TEST(Light, SoftPointLightKeepsItsIntensity) {
  LightDesc d;
  d.type = LightType::Point;
  d.energy = 100.0f;
  d.radius = 0.25f;
  d.world_from_light = at({0, 0, 5});
  // A disk of radiance I / (pi r^2) facing the point: E = I / (h^2 + r^2) exactly.
  const float expected = 100.0f / (4.0f * kPi) / (25.0f + 0.0625f);
  EXPECT_NEAR(irradiance(Light(d), {0, 0, 0}, {0, 0, 1}), expected, 1e-3f * expected);
}

TEST(Light, SunGivesItsStrengthAsIrradiance) {
  LightDesc d;
  d.type = LightType::Sun;
  d.energy = 3.0f;
  d.angle = 0.2f;
  Light light(d);  // shines down -Z
  EXPECT_NEAR(irradiance(light, {5, 5, 0}, {0, 0, 1}), 3.0f * std::cos(0.0f), 3.0f * 0.006f);
  LightSample s;
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(light.sample({}, {i / 100.0f, (i * 37 % 100) / 100.0f}, s));
    EXPECT_LE(std::acos(s.wi.z), 0.1f + 1e-4f);  // within half the apparent diameter
  }
}

TEST(Light, SpotIsDarkOutsideItsConeAndPointLikeOnAxis) {
  LightDesc d;
  d.type = LightType::Spot;
  d.energy = 50.0f;
  d.spot_size = 0.5f;
  d.spot_blend = 0.2f;
  d.world_from_light = at({0, 0, 2});
  Light light(d);
  EXPECT_NEAR(irradiance(light, {0, 0, 0}, {0, 0, 1}, 1), 50.0f / (4.0f * kPi * 4.0f), 1e-5f);
  EXPECT_EQ(irradiance(light, {2, 0, 0}, {0, 0, 1}, 1), 0.0f);
}

// Irradiance on the axis of a uniform rectangle emitter (radiance L) at distance c, from the
// form factor of a rectangle seen from a point above its corner, summed over four quarters.
double rectangle_irradiance_on_axis(double L, double a, double b, double c) {
  const double x = 0.5 * a / c, y = 0.5 * b / c;
  const double f = x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
                   y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y));
  return 4.0 * L * 0.5 * f;
}

// An area light of power 40 W at height z, shining down.
LightDesc area_light(AreaShape shape, float size, float size_y, float z) {
  LightDesc d;
  d.type = LightType::Area;
  d.shape = shape;
  d.size = size;
  d.size_y = size_y;
  d.energy = 40.0f;
  d.world_from_light = at({0, 0, z});
  return d;
}

TEST(Light, AreaRectangleMatchesTheFormFactor) {
  Light light(area_light(AreaShape::Rectangle, 2.0f, 1.0f, 1.5f));
  const double radiance = 40.0 / (4.0 * 2.0);  // Cycles: P / (4 A)
  const double expected = rectangle_irradiance_on_axis(radiance, 2.0, 1.0, 1.5);
  EXPECT_NEAR(irradiance(light, {0, 0, 0}, {0, 0, 1}, 1 << 18), expected, 0.005 * expected);
  EXPECT_EQ(irradiance(light, {0, 0, 3}, {0, 0, -1}, 64), 0.0f);  // nothing from the back
}

// On the axis of a uniform ellipse (semi-axes p, q, radiance L) at distance c:
// E = L/2 * integral over phi of rho^2 / (c^2 + rho^2) = pi L p q / sqrt((c^2 + p^2)(c^2 + q^2)).
TEST(Light, AreaEllipseMatchesItsOnAxisClosedForm) {
  LightDesc d = area_light(AreaShape::Ellipse, 2.0f, 0.8f, 0.3f);
  const double p = 1.0, q = 0.4, c = 0.3;
  const double radiance = 40.0 / (4.0 * kPi * p * q);  // Cycles: P / (4 A), A = pi p q
  const double expected = kPi * radiance * p * q / std::sqrt((c * c + p * p) * (c * c + q * q));
  // Measured 0.06 % off with 2^18 samples (tolerance 0.5 %); a rectangle of that size is 19 % darker.
  EXPECT_NEAR(irradiance(Light(d), {0, 0, 0}, {0, 0, 1}, 1 << 18), expected, 0.005 * expected);
  d.shape = AreaShape::Rectangle;
  EXPECT_LT(irradiance(Light(d), {0, 0, 0}, {0, 0, 1}, 1 << 18), 0.9 * expected);
}

// The sun's directions fill a disk of radius tan(angle / 2) in the plane across its axis
// uniformly: the mean squared offset is tan^2(angle / 2) / 2 and the largest reaches the rim.
TEST(Light, SunAngleFillsItsDiskUniformly) {
  LightDesc d;
  d.type = LightType::Sun;
  d.angle = 0.4f;
  const Light light(d);
  const double tan_half = std::tan(0.2);
  Pcg32 rng(3, 1);
  double sum_sq = 0.0, largest = 0.0;
  const int count = 1 << 16;
  for (int i = 0; i < count; ++i) {
    LightSample s;
    ASSERT_TRUE(light.sample({}, rng.next_2d(), s));
    const double offset = std::hypot(s.wi.x, s.wi.y) / s.wi.z;  // tangent of the angle to the axis
    sum_sq += offset * offset;
    largest = std::max(largest, offset);
  }
  // Measured 0.26 % off (tolerance 1 %); with angle 0 every offset is 0.
  EXPECT_NEAR(sum_sq / count, 0.5 * tan_half * tan_half, 0.01 * 0.5 * tan_half * tan_half);
  EXPECT_GT(largest, 0.99 * tan_half);
  EXPECT_LE(largest, tan_half * (1.0 + 1e-4));
}

TEST(Light, DiskHasThePiOverFourArea) {
  LightDesc d;
  d.type = LightType::Area;
  d.shape = AreaShape::Disk;
  d.size = 1.0f;
  d.energy = 10.0f;
  d.world_from_light = at({0, 0, 20});
  // Far away the disk is a point source of intensity L * A = P / 4 on its axis.
  EXPECT_NEAR(irradiance(Light(d), {0, 0, 0}, {0, 0, 1}), 10.0f / 4.0f / 400.0f, 1e-3f * 10.0f / 1600.0f);
}

// Issue 13: a light without a direction, or one whose premultiplied radiance overflows.
TEST(Light, RejectsAZeroAxisNonFiniteMatricesAndOverflowingRadiance) {
  LightDesc sun;
  sun.type = LightType::Sun;
  sun.world_from_light.m[2][2] = 0.0f;  // -Z scaled to 0: no direction
  EXPECT_THROW(Light{sun}, InputError);
  LightDesc point;
  point.world_from_light.m[2][2] = 0.0f;
  EXPECT_NO_THROW(Light{point});  // a point light needs no direction
  point.world_from_light.m[0][3] = std::nanf("");
  EXPECT_THROW(Light{point}, InputError);
  LightDesc bright;
  bright.type = LightType::Sun;
  bright.energy = 1e19f;
  bright.color = Rgb(100.0f);  // 1e21 > limits::kMaxEmission
  EXPECT_THROW(Light{bright}, InputError);
}

}  // namespace
}  // namespace morpho
