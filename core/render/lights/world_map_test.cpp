// The world map (importance sampling of a world that varies): its sampling matches its density
// (chi-square), the density integrates to 1 over the sphere, and on a sky with a small bright sun
// the irradiance estimator's variance falls by orders of magnitude against uniform directions
// while both agree with the closed form.
#include "render/lights/world_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "render/bsdf/chi2_test_util.h"
#include "render/sampling.h"

namespace morpho {
namespace {

// A sky of radiance 0.5 with a sun of radiance 20000 within 1.5 degrees of `sun_direction`.
const Vec3 kSun = normalize(Vec3(0.3f, 0.2f, 0.9f));
const float kSunCos = std::cos(1.5f * kPi / 180.0f);
Rgb sun_sky(Vec3 d) { return dot(normalize(d), kSun) > kSunCos ? Rgb(20000.0f) : Rgb(0.5f); }

TEST(WorldMap, SamplingMatchesItsDensity) {
  // A smooth but strongly varying world (chi-square bins need no sub-cell sun).
  auto gradient = [](Vec3 d) { return Rgb(0.05f + std::pow(std::max(0.0f, d.z + 0.3f * d.x), 3.0f) * 10.0f); };
  const WorldMap map(64, gradient);
  const test::Chi2Result r = test::chi2_direction_test(
      [&](Vec2 u, Vec3& wi) {
        float pdf;
        return map.sample(u, wi, pdf);
      },
      [&](Vec3 w) { return double(map.pdf(w)); }, 400000, 16, 32, 3, 16);
  EXPECT_GT(r.p_value, 1e-3) << "chi2 " << r.statistic << " dof " << r.degrees_of_freedom;
  EXPECT_NEAR(r.integrated_pdf, 1.0, 2e-3);
  EXPECT_EQ(r.sampled_fraction, 1.0);
}

TEST(WorldMap, SampledDensityIsTheEvaluatedOne) {
  const WorldMap map(256, sun_sky);
  Pcg32 rng(5, 1);
  for (int i = 0; i < 2000; ++i) {
    Vec3 d;
    float pdf;
    ASSERT_TRUE(map.sample(rng.next_2d(), d, pdf));
    EXPECT_NEAR(length(d), 1.0f, 1e-5f);
    EXPECT_NEAR(map.pdf(d) / pdf, 1.0f, 1e-3f);  // MIS sees the density sampling used
  }
}

TEST(WorldMap, SunInTheSkyIsFoundByImportanceSampling) {
  // Irradiance on an upward surface E = int L max(cos, 0) dw: the sky gives 0.5 pi, the sun
  // 20000 * 2 pi (1 - cos 1.5 deg) * cos(theta_sun) (small cone).
  const double sky = 0.5 * M_PI;
  const double sun = 20000.0 * 2.0 * M_PI * (1.0 - double(kSunCos)) * double(kSun.z);
  const double expected = sky + sun;
  const WorldMap map(1024, sun_sky);
  // The mean (for the light picker's weights) errs upwards by the sun's border cells.
  const double mean = (0.5 * 4 * M_PI + 20000.0 * 2 * M_PI * (1 - kSunCos)) / (4 * M_PI);
  EXPECT_GT(map.mean_luminance(), 0.99 * mean);
  EXPECT_LT(map.mean_luminance(), 1.5 * mean);
  const int n = 200000;
  Pcg32 rng(11, 3);
  double sum_is = 0, sum2_is = 0, sum_u = 0, sum2_u = 0;
  for (int i = 0; i < n; ++i) {
    Vec3 d;
    float pdf;
    double value = 0.0;
    if (map.sample(rng.next_2d(), d, pdf)) value = double(sun_sky(d).g) * std::max(0.0f, d.z) / double(pdf);
    sum_is += value;
    sum2_is += value * value;
    const Vec2 u = rng.next_2d();
    const float z = 1.0f - 2.0f * u.x, r = std::sqrt(std::max(0.0f, 1.0f - z * z)), phi = kTwoPi * u.y;
    const Vec3 w(r * std::cos(phi), r * std::sin(phi), z);
    const double uniform = double(sun_sky(w).g) * std::max(0.0f, z) * 4.0 * M_PI;
    sum_u += uniform;
    sum2_u += uniform * uniform;
  }
  const double mean_is = sum_is / n, var_is = sum2_is / n - mean_is * mean_is;
  const double mean_u = sum_u / n, var_u = sum2_u / n - mean_u * mean_u;
  EXPECT_NEAR(mean_is, expected, 0.01 * expected);
  EXPECT_NEAR(mean_u, expected, 5.0 * std::sqrt(var_u / n));
  EXPECT_GT(var_u / var_is, 100.0) << "variance uniform " << var_u << " importance " << var_is;
}

// The map's grid direction for (u, v) (world_map.h: theta = pi v from +z, phi = 2 pi u from +x).
Vec3 grid_direction(float u, float v) {
  const float theta = kPi * v, phi = kTwoPi * u;
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

TEST(WorldMap, CornersAloneValueEveryCellThatASunWiderThanACellsDiagonalCovers) {
  // The map evaluates cell corners only (one evaluation per cell). A disc wider than a cell's
  // diagonal that covers a cell's centre covers one of its corners too, so each cell near such a
  // sun gets the value that the centre and the four corners would give (the map before), wherever
  // the sun lies. (Blender's sun disc, 0.53 degrees, is 1.5 cells of the default 1024 map.)
  const int width = 64, height = 32;
  Pcg32 rng(3, 7);
  for (int trial = 0; trial < 30; ++trial) {
    const Vec2 u = rng.next_2d();
    const float z = 0.8f * (2.0f * u.x - 1.0f), r = std::sqrt(1.0f - z * z), phi = kTwoPi * u.y;
    const Vec3 sun(r * std::cos(phi), r * std::sin(phi), z);
    // Diameter 1.45 cells (pi / height each); cells away from the equator are narrower.
    const float cos_radius = std::cos(0.725f * kPi / float(height));
    auto world = [&](Vec3 d) { return dot(normalize(d), sun) > cos_radius ? Rgb(1000.0f) : Rgb(0.1f); };
    const WorldMap map(width, world);
    const float sky_pdf = map.pdf(grid_direction(0.5f / width, 16.5f / height) * -1.0f);  // a sky cell's centre: checked below
    int sun_cells = 0;
    for (int row = 0; row < height; ++row) {
      for (int col = 0; col < width; ++col) {
        const float u0 = float(col) / width, u1 = float(col + 1) / width, v0 = float(row) / height, v1 = float(row + 1) / height;
        const Vec3 centre = grid_direction(0.5f * (u0 + u1), 0.5f * (v0 + v1));
        if (dot(centre, sun) < std::cos(4.0f * kPi / float(height))) continue;
        float five = world(centre).g;
        for (const Vec3 corner : {grid_direction(u0, v0), grid_direction(u1, v0), grid_direction(u0, v1), grid_direction(u1, v1)}) {
          five = std::max(five, world(corner).g);
        }
        sun_cells += five > 1.0f;
        EXPECT_NEAR(map.pdf(centre) / sky_pdf, five / 0.1f, 1e-3f * five / 0.1f) << "sun " << trial << " cell " << row << ", " << col;
      }
    }
    EXPECT_GE(sun_cells, 1);
    ASSERT_LT(world(grid_direction(0.5f / width, 16.5f / height) * -1.0f).g, 1.0f) << "the reference direction must be sky";
  }
}

TEST(WorldMap, BlackWorldHasNoMap) {
  const WorldMap map(32, [](Vec3) { return Rgb(0.0f); });
  EXPECT_TRUE(map.empty());
  Vec3 d;
  float pdf;
  EXPECT_FALSE(map.sample({0.3f, 0.7f}, d, pdf));
  EXPECT_EQ(map.pdf(Vec3(0, 0, 1)), 0.0f);
}

// A farm's tiles get their frame's map as cells (Scene.world_map -> keep_world_map): the map
// made from them must sample and weigh every direction as the map they came from, bit for bit
// (the tiles then equal the whole frame), and refuse cells it cannot be.
TEST(WorldMap, AMapFromItsCellsIsTheSameMap) {
  const WorldMap built(128, sun_sky);
  const WorldMap copied(128, built.cells());
  ASSERT_EQ(copied.width(), 128);
  ASSERT_EQ(copied.height(), 64);
  EXPECT_EQ(copied.mean_luminance(), built.mean_luminance());
  Pcg32 rng(11, 3);
  for (int i = 0; i < 4000; ++i) {
    const Vec2 u = rng.next_2d();
    Vec3 a, b;
    float pdf_a = 0.0f, pdf_b = 0.0f;
    ASSERT_EQ(built.sample(u, a, pdf_a), copied.sample(u, b, pdf_b));
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.z, b.z);
    EXPECT_EQ(pdf_a, pdf_b);
    EXPECT_EQ(built.pdf(a), copied.pdf(a));
  }
  std::vector<float> cells = built.cells();
  EXPECT_THROW(WorldMap(128, std::vector<float>(cells.begin(), cells.end() - 1)), std::invalid_argument);
  EXPECT_THROW(WorldMap(1, std::vector<float>{}), std::invalid_argument);
  cells[5] = -1.0f;
  EXPECT_THROW(WorldMap(128, cells), std::invalid_argument);
  cells[5] = std::nanf("");
  EXPECT_THROW(WorldMap(128, cells), std::invalid_argument);
}

// A kept map is what shared_world_map returns for its key, without building one.
TEST(WorldMap, AKeptMapIsFoundByItsKey) {
  const auto map = std::make_shared<const WorldMap>(64, sun_sky);
  const uint64_t key = 0x5eed5eed12345678ull;
  keep_world_map(key, map);
  const uint64_t built = world_maps_built();
  EXPECT_EQ(shared_world_map(key, 64, [](Vec3) { return Rgb(1.0f); }).get(), map.get());
  EXPECT_EQ(world_maps_built(), built);
}

}  // namespace
}  // namespace morpho
