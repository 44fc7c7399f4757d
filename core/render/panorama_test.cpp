#include "render/panorama.h"

#include <gtest/gtest.h>

#include <cmath>

namespace morpho {
namespace {

PanoramaDesc of_type(PanoramaType type) {
  PanoramaDesc d;
  d.type = type;
  return d;
}

void expect_round_trip(const Panorama& pano, Vec2 uv, float tolerance) {
  Vec3 d;
  ASSERT_TRUE(pano.direction_from_uv(uv, d)) << uv.x << ", " << uv.y;
  EXPECT_NEAR(length(d), 1.0f, 1e-5f);
  Vec2 back;
  ASSERT_TRUE(pano.uv_from_direction(d, back)) << "type " << int(pano.desc().type) << " at " << uv.x << ", " << uv.y;
  EXPECT_NEAR(back.x, uv.x, tolerance) << "v " << uv.y;
  EXPECT_NEAR(back.y, uv.y, tolerance) << "u " << uv.x;
}

TEST(Panorama, EveryTypeRoundTripsFilmPositionsInsideTheLens) {
  PanoramaDesc narrow = of_type(PanoramaType::Equirectangular);
  narrow.latitude_min = -0.3f;
  narrow.latitude_max = 1.1f;
  narrow.longitude_min = -2.0f;
  narrow.longitude_max = 0.5f;
  PanoramaDesc wide_fisheye = of_type(PanoramaType::FisheyeEquidistant);
  wide_fisheye.fisheye_fov = 1.5f * kPi;  // beyond a hemisphere
  const PanoramaDesc descs[] = {of_type(PanoramaType::Equirectangular), narrow, wide_fisheye,
                                of_type(PanoramaType::FisheyeEquidistant), of_type(PanoramaType::FisheyeEquisolid),
                                of_type(PanoramaType::FisheyeLensPolynomial), of_type(PanoramaType::MirrorBall),
                                of_type(PanoramaType::EquiangularCubemapFace)};
  for (const PanoramaDesc& desc : descs) {
    const Panorama pano(desc, 36.0f, 24.0f);
    int inside = 0;
    for (int i = 1; i < 20; ++i) {
      for (int j = 1; j < 20; ++j) {
        const Vec2 uv(i / 20.0f, j / 20.0f);
        Vec3 d;
        if (!pano.direction_from_uv(uv, d)) continue;
        ++inside;
        // The equirectangular poles lose the longitude; skip the rows next to them.
        if (desc.type == PanoramaType::Equirectangular && std::abs(std::abs(d.z) - 1.0f) < 1e-3f) continue;
        // The mirror ball's rim all reflects to the one direction straight behind it.
        if (desc.type == PanoramaType::MirrorBall && d.y > 0.999f) continue;
        expect_round_trip(pano, uv, 2e-4f);
      }
    }
    EXPECT_GT(inside, 150) << "type " << int(desc.type);
  }
}

TEST(Panorama, EquirectangularDefaultsAreCyclesEnvironmentMapping) {
  // With the default ranges the film is Cycles' direction_to_equirectangular (and Blender's
  // Environment Texture): u = (atan2(y, x) - pi) / (-2 pi), v = (acos(z) - pi) / (-pi).
  const Panorama pano(of_type(PanoramaType::Equirectangular), 36.0f, 24.0f);
  for (int i = 0; i < 40; ++i) {
    const float phi = -3.0f + 0.15f * i, theta = 0.1f + 0.07f * i;
    const Vec3 d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    Vec2 uv;
    ASSERT_TRUE(pano.uv_from_direction(d, uv));
    EXPECT_NEAR(uv.x, (std::atan2(d.y, d.x) - kPi) / (-2.0f * kPi), 1e-5f);
    EXPECT_NEAR(uv.y, (std::acos(d.z) - kPi) / (-kPi), 1e-5f);
  }
  Vec3 d;
  ASSERT_TRUE(pano.direction_from_uv({0.5f, 0.5f}, d));  // the centre looks along +X
  EXPECT_NEAR(d.x, 1.0f, 1e-6f);
  ASSERT_TRUE(pano.direction_from_uv({0.75f, 0.5f}, d));  // a quarter to the right: -Y
  EXPECT_NEAR(d.y, -1.0f, 1e-6f);
  ASSERT_TRUE(pano.direction_from_uv({0.3f, 1.0f}, d));  // the top row: straight up
  EXPECT_NEAR(d.z, 1.0f, 1e-6f);
}

TEST(Panorama, EquirectangularWithAnEmptyLatitudeRangeShowsOneLatitude) {
  PanoramaDesc desc = of_type(PanoramaType::Equirectangular);
  desc.latitude_min = desc.latitude_max = 0.2f;
  const Panorama pano(desc, 36.0f, 24.0f);
  Vec3 a, b;
  ASSERT_TRUE(pano.direction_from_uv({0.3f, 0.1f}, a));
  ASSERT_TRUE(pano.direction_from_uv({0.3f, 0.9f}, b));
  EXPECT_NEAR(a.z, std::sin(0.2f), 1e-6f);
  EXPECT_NEAR(b.z, a.z, 1e-6f);
  Vec2 uv;
  EXPECT_FALSE(pano.uv_from_direction(a, uv));  // no unique film position
}

TEST(Panorama, FisheyeEquidistantAngleGrowsLinearlyToTheRim) {
  PanoramaDesc desc = of_type(PanoramaType::FisheyeEquidistant);
  desc.fisheye_fov = 2.0f;
  const Panorama pano(desc, 36.0f, 24.0f);
  Vec3 d;
  for (float r : {0.0f, 0.25f, 0.5f, 0.999f}) {
    ASSERT_TRUE(pano.direction_from_uv({0.5f, 0.5f + 0.5f * r}, d));
    EXPECT_NEAR(std::acos(d.x), r * 1.0f, 1e-5f);  // theta = r fov / 2
    EXPECT_GE(d.z, 0.0f);                          // upwards on the film is +Z
  }
  ASSERT_TRUE(pano.direction_from_uv({0.9f, 0.5f}, d));
  EXPECT_LT(d.y, 0.0f);  // right on the film is -Y
  EXPECT_FALSE(pano.direction_from_uv({0.95f, 0.95f}, d));  // outside the circle
}

TEST(Panorama, FisheyeEquisolidFollowsItsMappingFunction) {
  PanoramaDesc desc = of_type(PanoramaType::FisheyeEquisolid);
  desc.fisheye_lens_mm = 8.0f;
  desc.fisheye_fov = kPi;
  const Panorama pano(desc, 36.0f, 24.0f);
  for (float theta : {0.1f, 0.5f, 1.0f, 1.5f}) {
    const float r = 2.0f * 8.0f * std::sin(0.5f * theta);  // mm on the sensor
    Vec3 d;
    ASSERT_TRUE(pano.direction_from_uv({0.5f + r / 36.0f, 0.5f}, d));
    EXPECT_NEAR(std::acos(d.x), theta, 1e-4f);
  }
  Vec3 d;  // beyond half the field of view: r > 2 f sin(fov / 4)
  EXPECT_FALSE(pano.direction_from_uv({0.5f + 2.0f * 8.0f * std::sin(kPi / 4) / 36.0f + 0.01f, 0.5f}, d));
}

TEST(Panorama, DefaultLensPolynomialApproximatesThe50mmPerspectiveLens) {
  // Cycles' default coefficients fit theta = atan(r / 50 mm) on a 36 mm sensor.
  const Panorama pano(of_type(PanoramaType::FisheyeLensPolynomial), 36.0f, 24.0f);
  for (float r : {0.0f, 5.0f, 10.0f, 17.0f}) {
    Vec3 d;
    ASSERT_TRUE(pano.direction_from_uv({0.5f + r / 36.0f, 0.5f}, d));
    EXPECT_NEAR(std::acos(clamp(d.x, -1.0f, 1.0f)), std::atan(r / 50.0f), 2e-3f);
  }
}

TEST(Panorama, MirrorBallCentreLooksBackAndItsRimBehind) {
  const Panorama pano(of_type(PanoramaType::MirrorBall), 36.0f, 24.0f);
  Vec3 d;
  ASSERT_TRUE(pano.direction_from_uv({0.5f, 0.5f}, d));
  EXPECT_NEAR(d.y, -1.0f, 1e-6f);
  ASSERT_TRUE(pano.direction_from_uv({0.5f + 0.5f * std::sqrt(0.5f), 0.5f}, d));  // 45 degree normal
  EXPECT_NEAR(d.x, 1.0f, 1e-5f);  // reflects sideways
  ASSERT_TRUE(pano.direction_from_uv({0.5f, 0.99999f}, d));
  EXPECT_GT(d.y, 0.99f);  // the rim sees what is behind the ball
  EXPECT_FALSE(pano.direction_from_uv({0.95f, 0.95f}, d));
}

}  // namespace
}  // namespace morpho
