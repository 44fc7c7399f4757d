// The light sampler: the alias table picks entries in proportion to their weights, zero-power
// lights are left out, emissive mesh triangles become lights whose sampled densities integrate to
// one, and the sampler's pick probabilities follow the lights' powers.
#include "render/lights/scene_lights.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include <unistd.h>

#include "render/bsdf/chi2_test_util.h"
#include "render/sampling.h"
#include "shading/images.h"
#include "shading/program_builder_test_util.h"

namespace morpho {
namespace {

TEST(AliasTable, PicksInProportionToTheWeights) {
  const std::vector<float> weights{1.0f, 0.0f, 3.0f, 0.5f, 5.5f};
  const AliasTable table(weights);
  ASSERT_FALSE(table.empty());
  std::vector<int> counts(weights.size(), 0);
  Pcg32 rng(1, 1);
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    float pmf;
    const uint32_t k = table.sample(rng.next_float(), pmf);
    ++counts[k];
    EXPECT_FLOAT_EQ(pmf, weights[k] / 10.0f);
  }
  EXPECT_EQ(counts[1], 0);
  for (size_t k = 0; k < weights.size(); ++k) {
    const double p = weights[k] / 10.0;
    EXPECT_NEAR(double(counts[k]) / n, p, 4.0 * std::sqrt(p * (1 - p) / n) + 1e-9) << k;
  }
  EXPECT_TRUE(AliasTable(std::vector<float>{0.0f, 0.0f}).empty());
}

// One light (the common scene): every u picks it with probability 1, as the two-entry table's
// arithmetic would (sample's one-entry shortcut), up to u's ends.
TEST(AliasTable, OneEntryIsPickedWithProbabilityOne) {
  const AliasTable table(std::vector<float>{2.5f});
  ASSERT_EQ(table.size(), 1u);
  for (const float u : {0.0f, 1e-7f, 0.25f, 0.5f, 0.999f, std::nextafter(1.0f, 0.0f), 1.0f}) {
    float pmf = -1.0f;
    EXPECT_EQ(table.sample(u, pmf), 0u) << u;
    EXPECT_EQ(pmf, 1.0f) << u;
  }
  EXPECT_EQ(table.pmf(0), 1.0f);
}

struct QuadScene {
  std::vector<float> vertices{-0.5f, -0.5f, 1.0f, 0.5f, -0.5f, 1.0f, 0.5f, 0.5f, 1.0f, -0.5f, 0.5f, 1.0f};
  std::vector<uint32_t> triangles{0, 1, 2, 0, 2, 3};
  Scene scene;
  QuadScene(Rgb emission, bool with_lamp, const WorldDesc& world = {Rgb(0.0f), 1.0f}) {
    MeshArrays a;
    a.vertices = vertices.data();
    a.num_vertices = 4;
    a.triangles = triangles.data();
    a.num_triangles = 2;
    Material m;
    m.elements.push_back(EmissionElement{Tint{emission}});
    InstanceDesc inst;
    inst.mesh = scene.add_mesh("panel", a);
    inst.materials = {int32_t(scene.add_material(m))};
    scene.add_instance(inst);
    if (with_lamp) {
      LightDesc point;
      point.energy = 100.0f;
      scene.add_light(point);
      LightDesc dark;
      dark.energy = 0.0f;
      scene.add_light(dark);
    }
    scene.set_world(world);
    CameraDesc camera;
    camera.resolution_x = camera.resolution_y = 4;
    scene.set_camera(camera);
    scene.prepare();
    scene.prepare_shading(RenderSettings{});
  }
};

TEST(SceneLights, EmissiveTrianglesAreLightsWithConsistentDensities) {
  QuadScene q(Rgb(2.0f), false);
  const SceneLights lights(q.scene, true);
  ASSERT_EQ(lights.triangle_count(), 2u);
  EXPECT_NEAR(lights.triangle_pmf(0) + lights.triangle_pmf(1), 1.0f, 1e-6f);
  const Vec3 p(0.2f, -0.1f, 0.0f);
  auto sample = [&](Vec2 u, Vec3& wi) {
    LightChoice c;
    // One uniform number picks the light and the point: use u.x for both halves.
    const float select = u.x < 0.5f ? 0.25f : 0.75f;
    if (!lights.sample(p, 0.5f, select, {u.x < 0.5f ? 2.0f * u.x : 2.0f * u.x - 1.0f, u.y}, c)) return false;
    wi = c.sample.wi;
    return true;
  };
  auto pdf = [&](Vec3 wi) {
    // Where the ray from p meets the panel's plane z = 1.
    if (wi.z <= 0.0f) return 0.0;
    const Vec3 q = p + wi * ((1.0f - p.z) / wi.z);
    if (std::abs(q.x) > 0.5f || std::abs(q.y) > 0.5f) return 0.0;
    const uint32_t t = q.y < q.x ? 0u : 1u;  // the diagonal from (-0.5, -0.5) to (0.5, 0.5)
    const uint32_t light = lights.triangle_light(0, t);
    return double(lights.triangle_pmf(light) * SceneLights::triangle_pdf(lights.triangle(light), p, q));
  };
  const test::Chi2Result r = test::chi2_direction_test(sample, pdf, 40000, 32, 64, 1, 32);
  EXPECT_NEAR(r.integrated_pdf, 1.0, 0.01);
  EXPECT_GT(r.p_value, 1e-3) << r.statistic;
}

TEST(SceneLights, ZeroPowerLampsAreLeftOutAndPowerSetsThePicks) {
  QuadScene q(Rgb(2.0f), true);
  const SceneLights lights(q.scene, true);
  EXPECT_GT(lights.lamp_pmf(0), 0.0f);
  EXPECT_EQ(lights.lamp_pmf(1), 0.0f);  // energy 0
  // Point: 4 pi I = P (RGB mean); each triangle: both sides, pi A L.
  const float point = 100.0f, triangles = 2.0f * kPi * 1.0f * 2.0f;
  EXPECT_NEAR(lights.lamp_pmf(0), point / (point + triangles), 1e-4f);
  EXPECT_EQ(lights.world_pmf(), 0.0f);  // black world
  const std::vector<std::string> warnings = q.scene.warnings();
  bool warned = false;
  for (const std::string& w : warnings) warned |= w.find("light 1") != std::string::npos && w.find("skipped") != std::string::npos;
  EXPECT_TRUE(warned);
}

// As Cycles (scene/light.cpp, background MIS off for a world shader that does not vary): a
// uniform world is left to BSDF sampling, a world program (HDR, sky gradient) is a light source.
TEST(SceneLights, OnlyAWorldThatVariesIsALightSource) {
  const QuadScene uniform(Rgb(0.0f), true, WorldDesc{Rgb(0.5f), 1.0f});
  EXPECT_EQ(SceneLights(uniform.scene, true).world_pmf(), 0.0f);
  TestProgram sky;
  const int32_t direction = sky.slot(3), fac = sky.slot(1), radiance = sky.slot(3);
  sky.emit("geometry", {0, direction});
  sky.emit("gradient_texture", {0, direction, fac, radiance});
  WorldDesc varying{Rgb(0.5f), 1.0f};
  varying.program = std::make_shared<ShaderProgram>(sky.build());
  varying.radiance_slot = radiance;
  const QuadScene gradient(Rgb(0.0f), true, varying);
  const SceneLights lights(gradient.scene, true);
  EXPECT_GT(lights.world_pmf(), 0.0f);
  EXPECT_NEAR(lights.world_pmf() + lights.lamp_pmf(0), 1.0f, 1e-5f);
  EXPECT_EQ(SceneLights(gradient.scene, false).world_pmf(), 0.0f);  // world_lighting off
}

// An 8 x 4 float RGB equirectangular image, bright in texel (x, 1).
void write_world_image(const std::string& path, int x) {
  std::vector<float> pixels(8 * 4 * 3, 0.1f);
  for (int c = 0; c < 3; ++c) pixels[size_t((1 * 8 + x) * 3 + c)] = 50.0f;
  auto out = OIIO::ImageOutput::create(path);
  const OIIO::ImageSpec spec(8, 4, 3, OIIO::TypeDesc::FLOAT);
  ASSERT_TRUE(out && out->open(path, spec) && out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
  out->close();
}

// The scene's world: the image at `path` as an Environment Texture (interpolation 0 Linear,
// 1 Closest) on the direction.
void set_image_world(QuadScene& quad, const std::string& path, int interpolation) {
  TestProgram env;
  const int32_t direction = env.slot(3), color = env.slot(3), alpha = env.slot(1);
  env.emit("geometry", {0, direction});
  env.emit("environment_texture", {0, interpolation, 0, 0, direction, direction, direction, color, alpha});
  env.desc.image_count = 1;
  auto program = std::make_shared<ShaderProgram>(env.build());
  ImageDesc image;
  image.name = "world";
  image.path = path;
  image.colorspace = ImageColorSpace::Linear;
  program->bind_images(&quad.scene.images(), {quad.scene.images().add(image)});
  WorldDesc world{Rgb(0.5f), 1.0f};
  world.program = program;
  world.radiance_slot = color;
  quad.scene.set_world(world);
  quad.scene.prepare();
}

// The world's map is built once for renders of one world, whether of the same scene or of a new
// one made from the same data (a viewport redraw, an animation's next frame), and again when what
// it is made of changes: the image file, the program, the camera.
TEST(SceneLights, AWorldMapIsReusedUntilWhatItIsMadeOfChanges) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("morpho_world_map_" + std::to_string(::getpid()) + ".exr")).string();
  write_world_image(path, 2);
  constexpr int kWidth = 64;
  QuadScene first(Rgb(0.0f), true);
  set_image_world(first, path, 0);
  const uint64_t built = world_maps_built();
  const SceneLights a(first.scene, true, kWidth), b(first.scene, true, kWidth);
  EXPECT_EQ(&a.world_map(), &b.world_map());
  QuadScene same(Rgb(0.0f), true);
  set_image_world(same, path, 0);
  const SceneLights c(same.scene, true, kWidth);
  EXPECT_EQ(&c.world_map(), &a.world_map());
  EXPECT_EQ(world_maps_built(), built + 1);
  // Towards texel (x, 1) by Blender's equirectangular convention (op_image.cpp): phi = pi - 2 pi u,
  // theta = pi (1 - v), u = (x + 0.5) / 8, v = 1 - 1.5 / 4.
  const auto towards = [](int x) {
    const float theta = kPi * 1.5f / 4.0f, phi = kPi - kTwoPi * (float(x) + 0.5f) / 8.0f;
    return Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  };
  const float bright = a.world_map().pdf(towards(2));
  EXPECT_GT(bright, 10.0f * a.world_map().pdf(towards(6)));

  // The file rewritten (a repainted texture): a new scene's map follows it.
  write_world_image(path, 6);
  std::filesystem::last_write_time(path, std::filesystem::last_write_time(path) + std::chrono::seconds(2));
  QuadScene repainted(Rgb(0.0f), true);
  set_image_world(repainted, path, 0);
  const SceneLights d(repainted.scene, true, kWidth);
  EXPECT_NE(&d.world_map(), &a.world_map());
  EXPECT_EQ(world_maps_built(), built + 2);
  EXPECT_GT(d.world_map().pdf(towards(6)), 10.0f * d.world_map().pdf(towards(2)));

  // Another program (Closest instead of Linear) and another camera: rebuilt.
  QuadScene closest(Rgb(0.0f), true);
  set_image_world(closest, path, 1);
  const SceneLights e(closest.scene, true, kWidth);
  EXPECT_EQ(world_maps_built(), built + 3);
  CameraDesc moved;
  moved.resolution_x = moved.resolution_y = 4;
  moved.world_from_camera.m[0][3] = 1.0f;
  closest.scene.set_camera(moved);
  closest.scene.prepare();
  const SceneLights f(closest.scene, true, kWidth);
  EXPECT_NE(&f.world_map(), &e.world_map());
  EXPECT_EQ(world_maps_built(), built + 4);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace morpho
