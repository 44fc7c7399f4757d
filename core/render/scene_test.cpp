#include "render/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "base/error.h"
#include "render/renderer.h"

namespace morpho {
namespace {

std::vector<float> kQuad{-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};

MeshArrays quad(std::vector<uint32_t>& triangles) {
  MeshArrays a;
  a.vertices = kQuad.data();
  a.num_vertices = 4;
  a.triangles = triangles.data();
  a.num_triangles = uint32_t(triangles.size() / 3);
  return a;
}

CameraDesc looking_down() {
  CameraDesc c;
  c.projection = Projection::Orthographic;
  c.ortho_scale = 2.0f;
  c.world_from_camera.m[2][3] = 3.0f;
  c.resolution_x = c.resolution_y = 4;
  return c;
}

bool any_contains(const std::vector<std::string>& lines, const std::string& text) {
  for (const std::string& l : lines)
    if (l.find(text) != std::string::npos) return true;
  return false;
}

// Issue 13: Blender's scale 0 (and NaN, 1e-11-scale or far-away objects) crashed render() while
// warnings() said the instance was skipped.
TEST(Scene, UnusableInstancesAreSkippedWithAWarningAndRender) {
  std::vector<uint32_t> triangles{0, 1, 2, 0, 2, 3};
  const float scales[] = {0.0f, 1e-11f, std::nanf(""), INFINITY, 1e13f};
  for (float s : scales) {
    Scene scene;
    InstanceDesc desc;
    desc.mesh = scene.add_mesh("quad", quad(triangles));
    desc.name = "Hidden";
    for (int i = 0; i < 3; ++i) desc.world_from_object.m[i][i] = s;
    scene.add_instance(desc);
    scene.set_camera(looking_down());
    EXPECT_TRUE(any_contains(scene.warnings(), "object 'Hidden'")) << s;
    RenderSettings settings;
    settings.samples = 1;
    settings.transparent = true;
    const RenderResult r = render(scene, settings);
    EXPECT_EQ(scene.num_triangles(), 0u) << s;
    for (size_t i = 3; i < r.passes.combined.size(); i += 4) EXPECT_EQ(r.passes.combined[i], 0.0f) << s;
  }
}

// A motion key as unusable as those (scale 0 or 1e-11 mid-shutter, a placement beyond 1e12)
// leaves the object still, with a warning, and the frame renders it finite.
TEST(Scene, UnusableMotionKeysRenderTheObjectWithoutMotionBlur) {
  std::vector<uint32_t> triangles{0, 1, 2, 0, 2, 3};
  const float scales[] = {0.0f, 1e-11f, 1e13f};
  for (float s : scales) {
    Scene scene;
    InstanceDesc desc;
    desc.mesh = scene.add_mesh("quad", quad(triangles));
    desc.name = "Moving";
    desc.motion = {Transform{}, Transform{}};
    for (int i = 0; i < 3; ++i) desc.motion[1].m[i][i] = s;
    scene.add_instance(desc);
    scene.set_camera(looking_down());
    EXPECT_TRUE(any_contains(scene.warnings(), "object 'Moving': motion key 1")) << s;
    RenderSettings settings;
    settings.samples = 2;
    settings.transparent = true;
    const RenderResult r = render(scene, settings);
    EXPECT_EQ(scene.num_triangles(), 2u) << s;
    EXPECT_FALSE(scene.has_motion()) << s;
    for (float v : r.passes.combined) ASSERT_TRUE(std::isfinite(v)) << s;
    for (size_t i = 3; i < r.passes.combined.size(); i += 4) EXPECT_EQ(r.passes.combined[i], 1.0f) << s;
  }
}

TEST(Scene, EditsAndASecondRenderThrowWhileItRenders) {
  Scene scene;
  {
    const Scene::RenderScope rendering(scene, "render");
    EXPECT_TRUE(scene.rendering());
    EXPECT_THROW(scene.add_light(LightDesc{}), BusyError);
    EXPECT_THROW(scene.set_world(WorldDesc{}), BusyError);
    EXPECT_THROW(scene.set_camera(looking_down()), BusyError);
    EXPECT_THROW(scene.add_material(Material{}), BusyError);
    EXPECT_THROW((Scene::RenderScope{scene, "render"}), BusyError);
    EXPECT_NO_THROW(scene.warnings());
  }
  EXPECT_FALSE(scene.rendering());
  EXPECT_NO_THROW(scene.add_light(LightDesc{}));
}

// The arrays are borrowed: an index changed after add_mesh must not reach Embree.
TEST(Scene, IndicesChangedAfterAddMeshAreCaughtBeforeTheRender) {
  std::vector<uint32_t> triangles{0, 1, 2, 0, 2, 3};
  Scene scene;
  scene.add_instance({scene.add_mesh("quad", quad(triangles)), Transform{}, {}, 0});
  scene.set_camera(looking_down());
  RenderSettings settings;
  settings.samples = 1;
  EXPECT_NO_THROW(render(scene, settings));
  triangles[4] = 1000000;
  EXPECT_THROW(render(scene, settings), InputError);
}

TEST(Scene, SlotsBeyondTheObjectsUseTheLastOneAsInBlender) {
  std::vector<uint32_t> triangles{0, 1, 2, 0, 2, 3};
  std::vector<uint32_t> slots{5, 5};
  MeshArrays a = quad(triangles);
  a.material_indices = slots.data();
  Scene scene;
  Material red, green;
  red.elements.push_back(DiffuseElement{Tint{Rgb(1, 0, 0)}});
  green.elements.push_back(DiffuseElement{Tint{Rgb(0, 1, 0)}});
  const int32_t r = int32_t(scene.add_material(red)), g = int32_t(scene.add_material(green));
  scene.add_instance({scene.add_mesh("quad", a), Transform{}, {r, g}, 0, "Quad"});
  EXPECT_TRUE(any_contains(scene.warnings(), "material slot 5 but the object has 2 slot(s)"));
  scene.set_camera(looking_down());
  scene.prepare();
  RenderSettings settings;
  scene.prepare_shading(settings);
  EXPECT_EQ(scene.instances()[0].material(5)->elements.size(), 1u);
  EXPECT_EQ(std::get<DiffuseElement>(scene.instances()[0].material(5)->elements[0]).albedo.rgb.g, 1.0f);
}

TEST(Scene, VerticesBeyondTheCoordinateLimitAreSkippedLikeNaN) {
  std::vector<float> far{-1, -1, 0, 1, -1, 0, 1, 1, 0, 1e30f, 1, 0};
  std::vector<uint32_t> triangles{0, 1, 2, 0, 2, 3};
  MeshArrays a = quad(triangles);
  a.vertices = far.data();
  Scene scene;
  scene.add_instance({scene.add_mesh("far", a), Transform{}, {}, 0});
  EXPECT_TRUE(any_contains(scene.warnings(), "1 triangles with vertices beyond +-1e12 are skipped"));
  scene.set_camera(looking_down());
  RenderSettings settings;
  settings.samples = 1;
  EXPECT_NO_THROW(render(scene, settings));
}

}  // namespace
}  // namespace morpho
