// Motion blur through the whole renderer: Embree's traversal at a ray's time and the shading
// point built for it agree, and a moving or deforming emitter renders as the time average of its
// positions (the box-filtered edge of a strip), seen directly, in a mirror and in the shadow it
// casts, under the path integrator: every ray of a path is traced at the camera ray's time.
#include <gtest/gtest.h>

#include <cmath>

#include "render/integrator.h"
#include "render/renderer.h"
#include "render/scene_test_util.h"

namespace morpho {
namespace {

using test::turn_z;

struct Strip {  // x in [0, width], y in [-1, 1] at z = 0, facing +Z
  std::vector<float> vertices;
  std::vector<float> motion;  // steps of the deformed strip, when asked for
  std::vector<uint32_t> triangles{0, 1, 2, 0, 2, 3};
  explicit Strip(float width) : vertices{0, -1, 0, width, -1, 0, width, 1, 0, 0, 1, 0} {}
  MeshArrays arrays() const {
    MeshArrays a;
    a.vertices = vertices.data();
    a.num_vertices = 4;
    a.triangles = triangles.data();
    a.num_triangles = 2;
    if (!motion.empty()) {
      a.motion_vertices = motion.data();
      a.motion_steps = uint32_t(motion.size() / 12);
    }
    return a;
  }
  // The strip translated along x by offset(step) at each step.
  void deform(const std::vector<float>& offsets) {
    for (float dx : offsets)
      for (int v = 0; v < 4; ++v) {
        motion.push_back(vertices[3 * v] + dx);
        motion.push_back(vertices[3 * v + 1]);
        motion.push_back(vertices[3 * v + 2]);
      }
  }
};

Material emitter() {
  Material m;
  m.elements.push_back(EmissionElement{Tint{Rgb(1.0f)}});
  return m;
}

CameraDesc looking_down(int width, float height = 5.0f) {
  CameraDesc c;
  c.projection = Projection::Orthographic;
  c.ortho_scale = 4.0f;  // x in [-2, 2]
  c.world_from_camera.m[2][3] = height;
  c.resolution_x = width;
  c.resolution_y = 4;
  c.clip_end = 100.0f;
  return c;
}

// Expected brightness of pixel column `i` of `width` over x in [-2, 2]: the fraction of
// (position in the pixel, time) for which the strip [x0(t), x0(t) + w] covers the point.
float covered_fraction(int i, int width, float w, float (*x0)(float)) {
  const int n = 400;
  double sum = 0.0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const float x = -2.0f + 4.0f * (i + (a + 0.5f) / n) / width, t = (b + 0.5f) / n;
      sum += x >= x0(t) && x <= x0(t) + w;
    }
  return float(sum / (double(n) * n));
}

float linear_start(float t) { return -1.0f + 2.0f * t; }  // from x = -1 to x = 1 over the shutter

// Pixel column i's red channel in row 1, over `scale` (the unoccluded radiance).
float red(const RenderResult& r, int i, float scale = 1.0f) { return r.passes.combined[(size_t(1) * r.width + i) * 4] / scale; }

void expect_row_matches(const RenderResult& r, float w, float (*x0)(float), float tolerance) {
  for (int i = 0; i < r.width; ++i) EXPECT_NEAR(red(r, i), covered_fraction(i, r.width, w, x0), tolerance) << "column " << i;
}

// The strip as an emitter seen from above, rendered at 256 samples without bounces.
RenderResult render_strip(const Strip& strip, const std::vector<Transform>& motion) {
  Scene scene;
  InstanceDesc inst;
  inst.mesh = scene.add_mesh("strip", strip.arrays());
  inst.materials = {int32_t(scene.add_material(emitter()))};
  inst.motion = motion;
  scene.add_instance(inst);
  scene.set_world({Rgb(0.0f), 1.0f, std::nullopt});
  scene.set_camera(looking_down(32));
  RenderSettings settings;
  settings.samples = 256;
  settings.light_paths.max_bounces = 0;
  RenderResult r = render(scene, settings);
  EXPECT_EQ(scene.has_motion(), !motion.empty() || strip.arrays().motion_steps > 0);
  return r;
}

TEST(MotionBlur, MovingInstanceRendersAsTheTimeAverageOfItsPositions) {
  const Strip strip(0.5f);
  const RenderResult r = render_strip(strip, {turn_z(0.0f, {-1, 0, 0}), turn_z(0.0f, {0, 0, 0}), turn_z(0.0f, {1, 0, 0})});
  // 256 stratified time samples per pixel: the error of a 0/1 integrand stays below ~1/64.
  expect_row_matches(r, 0.5f, linear_start, 0.02f);
  // Without the motion keys the strip stays where its matrix puts it: the test can fail.
  const RenderResult still = render_strip(strip, {});
  EXPECT_GT(std::abs(still.passes.combined[(32 + 17) * 4] - r.passes.combined[(32 + 17) * 4]), 0.1f);
}

TEST(MotionBlur, DeformingMeshRendersAsTheTimeAverageOfItsSteps) {
  Strip strip(0.5f);
  strip.deform({-1.0f, 0.0f, 1.0f});
  expect_row_matches(render_strip(strip, {}), 0.5f, linear_start, 0.02f);
}

TEST(MotionBlur, ShadingPointIsWhereEmbreeFoundTheHit) {
  // A quad turning a quarter turn about Z while it moves and deforms: at every time the shading
  // point (triangle_at) lies on the ray at the hit distance, and its normal is the plane's.
  Strip strip(1.0f);
  strip.deform({0.0f, 0.3f});
  Scene scene;
  const uint32_t mesh = scene.add_mesh("strip", strip.arrays());
  InstanceDesc inst;
  inst.mesh = mesh;
  inst.motion = {turn_z(0.0f, {0, 0, 1}), turn_z(kPi / 4, {0.2f, 0, 1}), turn_z(kPi / 2, {0.4f, 0, 1})};
  scene.add_instance(inst);
  scene.set_camera(looking_down(8));
  scene.prepare();
  int hits = 0;
  for (float time : {0.0f, 0.2f, 0.5f, 0.77f, 1.0f}) {
    for (float x : {0.1f, 0.35f, 0.6f}) {
      Ray ray;
      ray.origin = {x, 0.2f, 4.0f};
      ray.direction = {0.05f, 0.0f, -1.0f};
      ray.time = time;
      Hit hit;
      if (!scene.embree().intersect(ray, hit)) continue;
      ++hits;
      SurfacePoint sp;
      ASSERT_TRUE(surface_point_from_hit(scene, ray, hit, sp));
      const Vec3 on_ray = ray.origin + ray.direction * hit.t;
      EXPECT_NEAR(length(sp.p - on_ray), 0.0f, 2e-5f) << "time " << time << " x " << x;
      EXPECT_NEAR(std::abs(sp.ng.z), 1.0f, 1e-5f);
    }
  }
  EXPECT_GE(hits, 10);
}

// A strip of width 0.5 at height 1 moving from x = -1 to x = 1 over the shutter (three keys,
// translated by the keys; the frame's placement is the middle key, as the exporter sends it).
// The scene keeps pointers to the strip's arrays: it must outlive the render.
InstanceDesc moving_strip(Scene& scene, const Strip& strip, const Material& material) {
  InstanceDesc inst;
  inst.mesh = scene.add_mesh("moving", strip.arrays());
  inst.materials = {int32_t(scene.add_material(material))};
  inst.world_from_object = turn_z(0.0f, {0, 0, 1});
  inst.motion = {turn_z(0.0f, {-1, 0, 1}), turn_z(0.0f, {0, 0, 1}), turn_z(0.0f, {1, 0, 1})};
  return inst;
}

// A wide strip at z = 0 under a camera at height 0.5 looking down (so the camera does not see
// what moves at height 1, only its reflection or shadow).
void add_floor(Scene& scene, const Material& material) {
  static const Strip floor(8.0f);
  InstanceDesc inst;
  inst.mesh = scene.add_mesh("floor", floor.arrays());
  inst.world_from_object = turn_z(0.0f, {-4, 0, 0});
  inst.materials = {int32_t(scene.add_material(material))};
  scene.add_instance(inst);
  scene.set_world({Rgb(0.0f), 1.0f, std::nullopt});
  scene.set_camera(looking_down(32, 0.5f));
}

// A white mirror floor shows the emitter above the camera: the bounce ray must be traced at the
// camera ray's time for the reflection to be the time average (at the middle of the shutter the
// reflection is a sharp strip over x in [0, 0.5]).
RenderResult render_moving_emitter_in_a_mirror(IntegratorKind integrator) {
  Scene scene;
  Material mirror;
  mirror.elements.push_back(MirrorElement{Tint{Rgb(1.0f)}});
  add_floor(scene, mirror);
  const Strip mover(0.5f);
  scene.add_instance(moving_strip(scene, mover, emitter()));
  RenderSettings settings;
  settings.samples = 256;
  settings.integrator = integrator;
  return render(scene, settings);
}

TEST(MotionBlur, ReflectionOfAMovingEmitterIsBlurredUnderThePathIntegrator) {
  ASSERT_EQ(RenderSettings().integrator, IntegratorKind::Path);
  const RenderResult r = render_moving_emitter_in_a_mirror(IntegratorKind::Path);
  expect_row_matches(r, 0.5f, linear_start, 0.02f);
  EXPECT_GT(r.stats.rays.secondary, 0u);
}

TEST(MotionBlur, ReflectionOfAMovingEmitterIsBlurredUnderTheWhittedTracerToo) {
  // The paper's tracer keeps the camera sample's time in its context for every ray of the tree
  // (a context built with the time in the wrong field traced every reflection at time 0).
  expect_row_matches(render_moving_emitter_in_a_mirror(IntegratorKind::Whitted), 0.5f, linear_start, 0.02f);
}

TEST(MotionBlur, ShadowOfAMovingOccluderIsBlurredUnderThePathIntegrator) {
  // A sun straight down on a diffuse floor, a grey strip moving at height 1: the floor's
  // radiance is rho E / pi times the fraction of the shutter its shadow ray is unoccluded, so the
  // shadow is the strip's time-averaged coverage (Bounces 0: no light off the strip's underside).
  Scene scene;
  Material floor, grey;
  const float rho = 0.5f, sun_irradiance = 3.0f;
  floor.elements.push_back(DiffuseElement{Tint{Rgb(rho)}});
  grey.elements.push_back(DiffuseElement{Tint{Rgb(0.5f)}});
  add_floor(scene, floor);
  const Strip mover(0.5f);
  scene.add_instance(moving_strip(scene, mover, grey));
  LightDesc sun;
  sun.type = LightType::Sun;
  sun.energy = sun_irradiance;
  scene.add_light(sun);
  RenderSettings settings;
  settings.samples = 256;
  settings.light_paths.max_bounces = 0;
  const RenderResult r = render(scene, settings);
  const float lit = rho * sun_irradiance / kPi;
  for (int i = 0; i < r.width; ++i) {
    EXPECT_NEAR(red(r, i, lit), 1.0f - covered_fraction(i, r.width, 0.5f, linear_start), 0.02f) << "column " << i;
  }
}

TEST(MotionBlur, MovingEmitterLightsTheSameByNextEventAndByBsdfRays) {
  // A moving emissive strip over a diffuse floor: next-event estimation must sample the strip
  // where it is at the path's time (as BSDF rays meet it), or the two strategies light the floor
  // with different pictures (NEE with the strip frozen at its frame placement). Compared over
  // column groups, within 5 standard errors of the two estimates.
  std::vector<std::vector<double>> profiles;
  std::vector<std::vector<double>> variances;
  for (auto strategy : {LightPathSettings::DirectLight::NextEventOnly, LightPathSettings::DirectLight::ForwardOnly,
                        LightPathSettings::DirectLight::MultipleImportance}) {
    Scene scene;
    Material floor;
    floor.elements.push_back(DiffuseElement{Tint{Rgb(0.8f)}});
    add_floor(scene, floor);
    const Strip mover(0.5f);
    scene.add_instance(moving_strip(scene, mover, emitter()));
    std::vector<double> profile(8, 0.0), variance(8, 0.0);
    const int seeds = 4;
    for (int seed = 0; seed < seeds; ++seed) {  // independent renders: the spread gives the error
      RenderSettings settings;
      settings.samples = 256;
      settings.seed = uint32_t(seed);
      settings.light_paths.max_bounces = 0;
      settings.light_paths.direct_light = strategy;
      const RenderResult r = render(scene, settings);
      for (int g = 0; g < 8; ++g) {
        double sum = 0.0;
        for (int y = 0; y < r.height; ++y)
          for (int i = 4 * g; i < 4 * g + 4; ++i) sum += r.passes.combined[(size_t(y) * r.width + i) * 4];
        const double mean = sum / (4.0 * r.height);
        profile[g] += mean / seeds;
        variance[g] += mean * mean / seeds;
      }
    }
    for (int g = 0; g < 8; ++g) variance[g] = std::max(0.0, variance[g] - profile[g] * profile[g]) / (seeds - 1);
    profiles.push_back(profile);
    variances.push_back(variance);
  }
  for (int s = 1; s < 3; ++s) {
    for (int g = 0; g < 8; ++g) {
      const double error = 5.0 * std::sqrt(variances[0][g] + variances[s][g]) + 2e-3 * profiles[0][g];
      EXPECT_NEAR(profiles[s][g], profiles[0][g], error) << "strategy " << s << " column group " << g;
    }
  }
  // The strip lights the floor under its swept path [-1, 1.5] most; not a flat picture.
  EXPECT_GT(profiles[0][4], 2.0 * profiles[0][0]);
}

}  // namespace
}  // namespace morpho
