// Blender's noise and Voronoi: gradient noise vanishes on the lattice, stays in range and is
// deterministic; Voronoi with zero randomness has its feature points on the lattice, where F1 is
// the distance to the nearest integer point (closed form).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shading/noise.h"
#include "shading/voronoi.h"

namespace morpho {
namespace {

TEST(Noise, VanishesOnTheLatticeAndStaysInRange) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-50.0f, 50.0f);
  for (int dims = 1; dims <= 4; ++dims) {
    const float lattice[4] = {3.0f, -7.0f, 12.0f, 1.0f};
    EXPECT_FLOAT_EQ(noise::snoise(dims, lattice), 0.0f) << dims;
    for (int i = 0; i < 2000; ++i) {
      const float p[4] = {u(rng), u(rng), u(rng), u(rng)};
      const float n = noise::snoise(dims, p);
      EXPECT_LE(std::fabs(n), 1.05f) << dims;
      EXPECT_EQ(n, noise::snoise(dims, p));
    }
  }
}

TEST(Noise, HashesAreUniformAndOrderSensitive) {
  double sum = 0.0;
  int collisions = 0;
  for (uint32_t k = 0; k < 10000; ++k) {
    sum += noise::hash_float_to_float(float(k));
    collisions += noise::hash_uint(k) == noise::hash_uint(k + 1);
  }
  EXPECT_NEAR(sum / 10000.0, 0.5, 0.01);
  EXPECT_EQ(collisions, 0);
  EXPECT_NE(noise::hash_uint2(1u, 2u), noise::hash_uint2(2u, 1u));
  EXPECT_NE(noise::hash_uint4(1u, 2u, 3u, 4u), noise::hash_uint4(1u, 2u, 4u, 3u));
}

TEST(Noise, FractalSumOfOneOctaveIsTheNoiseAndDetailBlends) {
  const float p[3] = {0.37f, 1.9f, -2.4f};
  EXPECT_FLOAT_EQ(noise::fractal_noise(3, p, 0.0f, 0.5f), noise::unoise(3, p));
  const float one = noise::fractal_noise(3, p, 1.0f, 0.5f), two = noise::fractal_noise(3, p, 2.0f, 0.5f);
  const float between = noise::fractal_noise(3, p, 1.5f, 0.5f);
  EXPECT_GE(between, std::min(one, two) - 1e-6f);
  EXPECT_LE(between, std::max(one, two) + 1e-6f);
}

TEST(Voronoi, ZeroRandomnessPutsFeaturePointsOnTheLattice) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-20.0f, 20.0f);
  for (int i = 0; i < 500; ++i) {
    const float p[3] = {u(rng), u(rng), u(rng)};
    const voronoi::Result f1 = voronoi::evaluate(3, p, voronoi::kF1, voronoi::kEuclidean, 0.0f, 1.0f, 0.0f);
    const Vec3 nearest(std::round(p[0]), std::round(p[1]), std::round(p[2]));
    EXPECT_NEAR(f1.distance, length(Vec3(p[0], p[1], p[2]) - nearest), 1e-4f);
    const voronoi::Result f2 = voronoi::evaluate(3, p, voronoi::kF2, voronoi::kEuclidean, 0.0f, 1.0f, 0.0f);
    EXPECT_GE(f2.distance, f1.distance);
    const voronoi::Result manhattan = voronoi::evaluate(2, p, voronoi::kF1, voronoi::kManhattan, 0.0f, 1.0f, 0.0f);
    EXPECT_NEAR(manhattan.distance, std::fabs(p[0] - std::round(p[0])) + std::fabs(p[1] - std::round(p[1])), 1e-4f);
  }
}

TEST(Voronoi, EdgeDistanceAndRadiusAreBounded) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-20.0f, 20.0f);
  for (int dims = 1; dims <= 4; ++dims) {
    for (int i = 0; i < 200; ++i) {
      const float p[4] = {u(rng), u(rng), u(rng), u(rng)};
      const auto edge = voronoi::evaluate(dims, p, voronoi::kDistanceToEdge, voronoi::kEuclidean, 0.0f, 1.0f, 1.0f);
      const auto radius = voronoi::evaluate(dims, p, voronoi::kNSphereRadius, voronoi::kEuclidean, 0.0f, 1.0f, 1.0f);
      EXPECT_GE(edge.distance, 0.0f);
      EXPECT_LE(edge.distance, 2.0f);
      EXPECT_GT(radius.radius, 0.0f);
      EXPECT_LE(radius.radius, 1.5f);
    }
  }
}

}  // namespace
}  // namespace morpho
