#include "render/renderer.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>

#include "base/error.h"
#include "base/limits.h"
#include "render/scene_test_util.h"

namespace morpho {
namespace {

using test::Quad;

CameraDesc camera_looking_down(float height, int size = 16) {
  CameraDesc c;
  c.projection = Projection::Orthographic;
  c.ortho_scale = 1.0f;
  c.world_from_camera.m[2][3] = height;
  c.resolution_x = c.resolution_y = size;
  c.clip_end = 1000.0f;
  return c;
}

Material lambert(float albedo) {
  Material m;
  m.elements.push_back(DiffuseElement{Tint{Rgb(albedo)}});
  return m;
}

float centre_pixel(const RenderResult& r, int channel = 0) {
  const int x = r.width / 2, y = r.height / 2;
  return r.passes.combined[(size_t(y) * r.width + x) * 4 + channel];
}

TEST(Renderer, LambertianPlaneUnderSunIsAlbedoOverPiTimesIrradianceCosine) {
  Quad quad(10.0f);
  Scene scene;
  const uint32_t mesh = scene.add_mesh("plane", quad.arrays());
  const uint32_t mat = scene.add_material(lambert(0.6f));
  scene.add_instance({mesh, Transform{}, {int32_t(mat)}, 1});
  LightDesc sun;
  sun.type = LightType::Sun;
  sun.energy = 5.0f;
  const float theta = 0.6f;  // tilt the sun about X
  sun.world_from_light.m[1][1] = std::cos(theta);
  sun.world_from_light.m[1][2] = -std::sin(theta);
  sun.world_from_light.m[2][1] = std::sin(theta);
  sun.world_from_light.m[2][2] = std::cos(theta);
  scene.add_light(sun);
  scene.set_world({Rgb(0.0f), 1.0f});
  scene.set_camera(camera_looking_down(3.0f));
  RenderSettings settings;
  settings.samples = 4;
  const RenderResult r = render(scene, settings);
  EXPECT_NEAR(centre_pixel(r), 0.6f / kPi * 5.0f * std::cos(theta), 1e-5f);
  EXPECT_EQ(centre_pixel(r, 3), 1.0f);
  EXPECT_GT(r.stats.rays.shadow, 0u);
}

TEST(Renderer, OccluderCastsAShadowAndTransparentFilmHasZeroAlphaOnMisses) {
  Quad ground(10.0f), blocker(0.2f, 1.0f);
  Scene scene;
  const uint32_t g = scene.add_mesh("ground", ground.arrays());
  const uint32_t b = scene.add_mesh("blocker", blocker.arrays());
  scene.add_instance({g, Transform{}, {}, 1});
  Transform shifted;
  shifted.m[0][3] = 3.0f;  // the blocker hangs above x = 3, off camera
  scene.add_instance({b, shifted, {}, 2});
  LightDesc point;
  point.type = LightType::Point;
  point.energy = 1000.0f;
  point.world_from_light.m[0][3] = 6.0f;  // light, blocker and the origin are collinear
  point.world_from_light.m[2][3] = 2.0f;
  scene.add_light(point);
  scene.set_world({Rgb(0.0f), 1.0f});
  scene.set_camera(camera_looking_down(5.0f));
  RenderSettings settings;
  settings.samples = 1;
  EXPECT_EQ(centre_pixel(render(scene, settings)), 0.0f);

  Scene empty;
  empty.set_camera(camera_looking_down(5.0f, 4));
  empty.set_world({Rgb(0.5f), 1.0f});
  settings.transparent = true;
  const RenderResult r = render(empty, settings);
  EXPECT_EQ(centre_pixel(r, 3), 0.0f);
  EXPECT_EQ(centre_pixel(r, 0), 0.0f);
  settings.transparent = false;
  EXPECT_FLOAT_EQ(centre_pixel(render(empty, settings), 0), 0.5f);
}

TEST(Renderer, MirrorReflectsTheWorld) {
  Quad quad(10.0f);
  Scene scene;
  const uint32_t mesh = scene.add_mesh("mirror", quad.arrays());
  Material mirror;
  mirror.elements.push_back(MirrorElement{Tint{Rgb(0.5f)}, FresnelModel::None, 1.5f});
  scene.add_instance({mesh, Transform{}, {int32_t(scene.add_material(mirror))}, 1});
  scene.set_world({Rgb(0.8f), 1.0f});
  scene.set_camera(camera_looking_down(2.0f));
  RenderSettings settings;
  settings.samples = 1;
  EXPECT_FLOAT_EQ(centre_pixel(render(scene, settings)), 0.4f);
  // Cycles' max bounces 0 is direct light: the light a surface scatters straight to the camera,
  // which for a mirror includes the world it reflects.
  settings.light_paths.max_bounces = 0;
  EXPECT_FLOAT_EQ(centre_pixel(render(scene, settings)), 0.4f);
  // The Whitted tracer follows no reflection at depth 0.
  settings.integrator = IntegratorKind::Whitted;
  EXPECT_FLOAT_EQ(centre_pixel(render(scene, settings)), 0.4f);
  settings.max_depth = 0;
  EXPECT_FLOAT_EQ(centre_pixel(render(scene, settings)), 0.0f);
}

TEST(Renderer, CancelStopsEarlyAndReportsIt) {
  Quad quad(10.0f);
  Scene scene;
  scene.add_instance({scene.add_mesh("plane", quad.arrays()), Transform{}, {}, 1});
  scene.set_camera(camera_looking_down(3.0f, 512));
  RenderSettings settings;
  settings.samples = 64;
  settings.tile_size = 8;
  int progress_calls = 0;
  RenderCallbacks callbacks;
  callbacks.progress = [&](int, int) { ++progress_calls; };
  callbacks.cancel = [] { return true; };
  const RenderResult r = render(scene, settings, callbacks);
  EXPECT_TRUE(r.cancelled);
  EXPECT_GE(progress_calls, 1);
  for (float v : r.passes.combined) ASSERT_TRUE(std::isfinite(v));
}

TEST(Renderer, RejectsASceneWithoutCamera) {
  Scene scene;
  EXPECT_THROW(render(scene, RenderSettings{}), InputError);
}

// A grey plane under an orthographic camera of size x size pixels (the plane's arrays are
// static: a scene borrows them).
void plane_under_camera(Scene& scene, int size) {
  static const Quad plane(10.0f);
  scene.add_instance({scene.add_mesh("plane", plane.arrays()), Transform{}, {}, 1});
  scene.set_camera(camera_looking_down(3.0f, size));
}

// Issue 13: cancel was checked only between tiles; one tile with a huge sample count never
// returned. It is checked before every row of every sample pass now.
TEST(Renderer, CancelStopsInsideOneHugeTile) {
  Scene scene;
  plane_under_camera(scene, 64);
  RenderSettings settings;
  settings.samples = limits::kMaxSamples;  // hours of work in one tile
  settings.tile_size = 4096;
  const auto start = std::chrono::steady_clock::now();
  RenderCallbacks callbacks;
  callbacks.cancel = [&] { return std::chrono::steady_clock::now() - start > std::chrono::milliseconds(200); };
  const RenderResult r = render(scene, settings, callbacks);
  EXPECT_TRUE(r.cancelled);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
}

// Issue 13: a progress callback editing the scene, or a second render, was undefined behaviour.
TEST(Renderer, TheSceneIsLockedWhileItRenders) {
  Scene scene;
  plane_under_camera(scene, 8);
  RenderSettings settings;
  settings.samples = 1;
  RenderCallbacks callbacks;
  bool second_render_refused = false;
  callbacks.progress = [&](int, int) {
    EXPECT_TRUE(scene.rendering());
    try {
      render(scene, settings);
    } catch (const BusyError&) {
      second_render_refused = true;
    }
    scene.add_light(LightDesc{});  // throws BusyError out of render()
  };
  EXPECT_THROW(render(scene, settings, callbacks), BusyError);
  EXPECT_TRUE(second_render_refused);
  EXPECT_FALSE(scene.rendering());
  EXPECT_NO_THROW(scene.add_light(LightDesc{}));
}

TEST(Renderer, ClampsDepthAndThreadsWithAWarningAndRejectsARegionOutsideTheFrame) {
  Scene scene;
  plane_under_camera(scene, 8);
  RenderSettings settings;
  settings.samples = 1;
  settings.max_depth = limits::kMaxDepth;
  settings.threads = limits::kMaxThreads;
  // max_depth is the Whitted integrator's recursion; the path integrator loops and ignores it.
  EXPECT_TRUE(render(scene, settings).warnings.empty());
  settings.integrator = IntegratorKind::Whitted;
  const RenderResult r = render(scene, settings);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("stop after 128 bounces"), std::string::npos) << r.warnings[0];
  EXPECT_LE(r.stats.threads, tbb::this_task_arena::max_concurrency());
  settings.region_x0 = settings.region_y0 = 100;
  settings.region_x1 = settings.region_y1 = 200;
  EXPECT_THROW(render(scene, settings), InputError);
}

// Issue 13: finite inputs whose product overflowed silently dropped every sample.
TEST(Renderer, ClampsSamplesThatWouldOverflowTheFilmAndSaysSo) {
  Quad quad(10.0f);
  Scene scene;
  const uint32_t mat = scene.add_material(lambert(1.0f));
  scene.add_instance({scene.add_mesh("plane", quad.arrays()), Transform{}, {int32_t(mat)}, 1});
  LightDesc point;
  point.energy = limits::kMaxEmission;
  point.world_from_light.m[2][3] = 1e-5f;  // 1 / d^2 ~ 1e9 on the pixel below
  scene.add_light(point);
  CameraDesc camera = camera_looking_down(3.0f, 1);
  camera.ortho_scale = 1e-4f;  // the one pixel lies right under the light
  scene.set_camera(camera);
  RenderSettings settings;
  settings.samples = 16;
  const RenderResult r = render(scene, settings);
  EXPECT_GT(r.stats.clamped_samples, 0u);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("clamped"), std::string::npos);
  for (float v : r.passes.combined) ASSERT_TRUE(std::isfinite(v));
  EXPECT_LE(centre_pixel(r), limits::kMaxSampleValue * 1.001f);  // the mean of clamped samples (float rounding)
}

}  // namespace
}  // namespace morpho
