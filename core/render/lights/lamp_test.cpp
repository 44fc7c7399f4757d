// The path integrator's lamps: the density a sample reports is the one a ray hitting the same
// point reports (MIS needs both strategies to agree), the densities integrate to one over the
// sphere of directions, sampling follows them (chi-square), and the sampled weights give the
// closed-form irradiance.
#include "render/lights/lamp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "render/bsdf/chi2_test_util.h"

namespace morpho {
namespace {

Transform pose(Vec3 position, float tilt_x = 0.0f) {
  Transform t;
  t.m[1][1] = std::cos(tilt_x);
  t.m[1][2] = -std::sin(tilt_x);
  t.m[2][1] = std::sin(tilt_x);
  t.m[2][2] = std::cos(tilt_x);
  t.m[0][3] = position.x;
  t.m[1][3] = position.y;
  t.m[2][3] = position.z;
  return t;
}

struct Case {
  std::string name;
  LightDesc desc;
};

std::vector<Case> sized_lamps() {
  std::vector<Case> cases;
  LightDesc point;
  point.type = LightType::Point;
  point.radius = 0.4f;
  point.world_from_light = pose({0.3f, -0.2f, 2.0f});
  cases.push_back({"point", point});
  LightDesc spot = point;
  spot.type = LightType::Spot;
  spot.spot_size = 1.2f;
  spot.spot_blend = 0.3f;
  cases.push_back({"spot", spot});
  for (AreaShape shape : {AreaShape::Square, AreaShape::Rectangle, AreaShape::Disk, AreaShape::Ellipse}) {
    LightDesc area;
    area.type = LightType::Area;
    area.shape = shape;
    area.size = 1.5f;
    area.size_y = 0.7f;
    area.world_from_light = pose({0.2f, 0.1f, 1.5f}, 0.3f);
    cases.push_back({"area " + std::to_string(int(shape)), area});
  }
  LightDesc sun;
  sun.type = LightType::Sun;
  sun.angle = 0.5f;
  sun.world_from_light = pose({}, 0.4f);
  cases.push_back({"sun", sun});
  return cases;
}

TEST(Lamps, SampledDensityEqualsTheDensityOfAHit) {
  const Vec3 p(0.0f, 0.0f, 0.0f);
  for (const Case& c : sized_lamps()) {
    const Light light(c.desc);
    Pcg32 rng(1, 2);
    int checked = 0;
    for (int i = 0; i < 2000; ++i) {
      LampSample s, hit;
      if (!sample_lamp(light, p, rng.next_2d(), s)) continue;
      ASSERT_FALSE(s.delta) << c.name;
      const float t_max = std::isinf(s.distance) ? s.distance : s.distance * 1.001f;
      ASSERT_TRUE(intersect_lamp(light, p, s.wi, t_max, hit)) << c.name;
      EXPECT_NEAR(hit.pdf, s.pdf, 2e-3f * s.pdf) << c.name;
      EXPECT_NEAR(hit.emission, s.emission, 2e-3f * s.emission) << c.name;
      if (!std::isinf(s.distance)) {
        EXPECT_NEAR(hit.distance, s.distance, 1e-4f * s.distance) << c.name;
      }
      ++checked;
    }
    EXPECT_GT(checked, 500) << c.name;
  }
}

TEST(Lamps, DensitiesIntegrateToOneAndSamplingFollowsThem) {
  const Vec3 p(0.0f, 0.0f, 0.0f);
  for (const Case& c : sized_lamps()) {
    if (c.name == "sun") continue;  // covered below: a 0.5 rad disk is too small for the bins
    const Light light(c.desc);
    auto sample = [&](Vec2 u, Vec3& wi) {
      LampSample s;
      if (!sample_lamp(light, p, u, s)) return false;
      wi = s.wi;
      return true;
    };
    auto pdf = [&](Vec3 wi) {
      LampSample hit;
      return intersect_lamp(light, p, wi, 1e30f, hit) ? double(hit.pdf) : 0.0;
    };
    const test::Chi2Result r = test::chi2_direction_test(sample, pdf, 60000, 24, 48, 7, 48);
    EXPECT_NEAR(r.integrated_pdf, r.sampled_fraction, 0.02) << c.name;
    EXPECT_GT(r.p_value, 1e-4) << c.name << " chi2 " << r.statistic;  // edges: a looser bound
    std::printf("[ lamp ] %-8s integral of pdf %.4f, sampled %.4f, chi2 p = %.3f\n", c.name.c_str(), r.integrated_pdf,
                r.sampled_fraction, r.p_value);
  }
  // The sun: directions uniform on its tangent disk, whose solid angle density integrates to 1.
  LightDesc sun = sized_lamps().back().desc;
  const Light light(sun);
  Pcg32 rng(3, 3);
  double integral = 0.0;
  const int n = 400000;
  const float cos_max = std::cos(0.25f);
  for (int i = 0; i < n; ++i) {  // uniform over the cone of half angle 0.25 around the sun
    const Vec2 u = rng.next_2d();
    const float z = 1.0f - u.x * (1.0f - cos_max), r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const Frame f = Frame::from_normal(-light.axis());
    const Vec3 wi = f.to_world({r * std::cos(kTwoPi * u.y), r * std::sin(kTwoPi * u.y), z});
    LampSample hit;
    if (intersect_lamp(light, p, wi, std::numeric_limits<float>::infinity(), hit)) integral += hit.pdf;
  }
  integral *= kTwoPi * (1.0f - cos_max) / n;
  EXPECT_NEAR(integral, 1.0, 0.01);
}

TEST(Lamps, AreaLightIrradianceMatchesTheFormFactor) {
  // A square of side a at height h above p, facing it: E = L pi F with the point-to-parallel-
  // rectangle form factor of four corner rectangles (Howell's catalogue, C-11).
  LightDesc desc;
  desc.type = LightType::Area;
  desc.size = 2.0f;
  desc.energy = 100.0f;
  desc.world_from_light = pose({0.0f, 0.0f, 1.5f});
  const Light light(desc);
  const double a = 1.0 / 1.5;  // half side over height
  const double corner = (a / std::sqrt(1 + a * a)) * std::atan(a / std::sqrt(1 + a * a)) * 2.0 / (2.0 * M_PI);
  const double radiance = light.rgb().g / light.area();
  const double expected = radiance * M_PI * 4.0 * corner;
  Pcg32 rng(4, 4);
  double sum = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    LampSample s;
    if (sample_lamp(light, {}, rng.next_2d(), s)) sum += s.emission * light.rgb().g * s.wi.z / s.pdf;
  }
  EXPECT_NEAR(sum / n, expected, 0.005 * expected);
}

TEST(Lamps, DeltaLampsAreNeverHitAndKeepCyclesUnits) {
  LightDesc point;
  point.type = LightType::Point;
  point.energy = 400.0f;
  point.world_from_light = pose({0.0f, 0.0f, 2.0f});
  const Light light(point);
  LampSample s, hit;
  ASSERT_TRUE(sample_lamp(light, {}, {0.5f, 0.5f}, s));
  EXPECT_TRUE(s.delta);
  // Irradiance at distance 2 of intensity P / (4 pi).
  EXPECT_NEAR(s.emission * light.rgb().g, 400.0f / (4.0f * kPi) / 4.0f, 1e-4f);
  EXPECT_FALSE(intersect_lamp(light, {}, {0.0f, 0.0f, 1.0f}, 1e30f, hit));
  EXPECT_EQ(lamp_power(Light(LightDesc{}), 1.0f) > 0.0f, true);
  LightDesc dark = point;
  dark.energy = 0.0f;
  EXPECT_EQ(lamp_power(Light(dark), 1.0f), 0.0f);
  LightDesc flat;
  flat.type = LightType::Area;
  flat.size = 0.0f;
  EXPECT_EQ(lamp_power(Light(flat), 1.0f), 0.0f);
}

}  // namespace
}  // namespace morpho
