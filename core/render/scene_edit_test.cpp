// Edits of a prepared scene: each must change what it says and keep everything else, the
// BVHs of untouched meshes above all, and leave the scene as a fresh build of its final state.
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.h"
#include "render/scene_test_util.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace morpho {
namespace {

using test::lambert;
using test::Quad;
using test::translated;

CameraDesc top_camera(int size = 8) {
  CameraDesc c;
  c.projection = Projection::Orthographic;
  c.ortho_scale = 8.0f;
  c.world_from_camera = translated(0, 0, 10);
  c.resolution_x = c.resolution_y = size;
  c.clip_end = 100.0f;
  return c;
}

// Which instance a ray straight down at (x, y) hits, or -1.
int hit_instance(const Scene& scene, float x, float y) {
  Hit hit;
  if (!scene.embree().intersect({{x, y, 5.0f}, {0, 0, -1}}, hit)) return -1;
  return int(hit.instance);
}

struct TwoQuads : ::testing::Test {
  Quad small{0.5f}, large{1.0f};
  Scene scene;
  uint32_t small_mesh = 0, large_mesh = 0, left = 0, right = 0;
  void SetUp() override {
    small_mesh = scene.add_mesh("small", small.arrays());
    large_mesh = scene.add_mesh("large", large.arrays());
    left = scene.add_instance({small_mesh, translated(-2, 0, 0), {}, 1});
    right = scene.add_instance({large_mesh, translated(2, 0, 0), {}, 2});
    scene.set_camera(top_camera());
    scene.prepare();
  }
};

TEST_F(TwoQuads, MovingAnInstanceRecommitsOnlyTheTopLevel) {
  const uint64_t builds = scene.embree().mesh_builds();
  EXPECT_EQ(builds, 0u);  // each mesh has one static user: flattened into the top level, no mesh BVH
  scene.set_instance_transform(left, translated(-2, 3, 0));
  scene.ensure_prepared();
  EXPECT_EQ(scene.embree().mesh_builds(), builds);  // re-flattened: no mesh BVH built
  EXPECT_EQ(hit_instance(scene, -2, 0), -1);
  EXPECT_EQ(hit_instance(scene, -2, 3), int(left));
  EXPECT_EQ(hit_instance(scene, 2, 0), int(right));
  EXPECT_EQ(scene.instances()[left].world_from_object.m[1][3], 3.0f);
}

TEST_F(TwoQuads, ReplacingAMeshRebuildsThatMeshAlone) {
  const uint64_t builds = scene.embree().mesh_builds();
  Quad huge(1.5f);
  scene.replace_mesh(small_mesh, "huge", huge.arrays());
  scene.ensure_prepared();
  EXPECT_EQ(scene.embree().mesh_builds(), builds);  // its one user re-flattened with the new triangles
  EXPECT_EQ(hit_instance(scene, -3.3f, 0), int(left));  // only the new, larger quad reaches here
  EXPECT_EQ(hit_instance(scene, 2.9f, 0), int(right));
  EXPECT_EQ(scene.instances()[left].mesh->name(), "huge");
}

// main's shader-node inputs through the edits: an edited instance's object_from_world (Object
// texture coordinates) and a replaced mesh's attributes, as a fresh build would have them.
TEST_F(TwoQuads, EditsKeepObjectFromWorldAndMeshAttributes) {
  const int32_t uv = scene.attribute_id("uv");  // a new attribute name: the next prepare binds it
  scene.ensure_prepared();
  scene.set_instance_transform(left, translated(-2, 3, 0));
  scene.ensure_prepared();
  const Vec3 back = scene.instances()[left].object_from_world.point(Vec3(-2, 3, 0));
  EXPECT_NEAR(back.x, 0.0f, 1e-6f);
  EXPECT_NEAR(back.y, 0.0f, 1e-6f);
  EXPECT_NEAR(back.z, 0.0f, 1e-6f);

  EXPECT_EQ(scene.instances()[left].mesh->attribute_by_id(uv), nullptr);
  Quad huge(1.5f);
  const std::vector<float> corners(2 * 3 * 2, 0.25f);
  MeshArrays arrays = huge.arrays();
  arrays.attributes.push_back({"uv", 2, corners.data()});
  scene.replace_mesh(small_mesh, "huge", arrays);
  scene.ensure_prepared();
  const MeshAttribute* attribute = scene.instances()[left].mesh->attribute_by_id(uv);
  ASSERT_NE(attribute, nullptr);
  EXPECT_EQ(attribute->components, 2);
}

TEST_F(TwoQuads, RemovedInstancesAreNotHitAndTheirIdIsReused) {
  scene.remove_instance(left);
  scene.ensure_prepared();
  EXPECT_EQ(hit_instance(scene, -2, 0), -1);
  EXPECT_EQ(scene.num_instances(), 1u);
  EXPECT_THROW(scene.remove_instance(left), InputError);
  const uint32_t again = scene.add_instance({large_mesh, translated(0, -3, 0), {}, 3});
  EXPECT_EQ(again, left);
  scene.ensure_prepared();
  EXPECT_EQ(hit_instance(scene, 0, -3), int(again));
}

TEST_F(TwoQuads, AMeshInUseCannotBeRemoved) {
  EXPECT_THROW(scene.remove_mesh(small_mesh), InputError);
  scene.remove_instance(left);
  scene.remove_mesh(small_mesh);
  EXPECT_EQ(scene.num_meshes(), 1u);
  EXPECT_THROW(scene.add_instance({small_mesh, Transform{}, {}, 0}), InputError);
  Quad other(0.25f);
  EXPECT_EQ(scene.add_mesh("other", other.arrays()), small_mesh);  // the id is reused
}

TEST_F(TwoQuads, ASingularMatrixTakesTheInstanceOutWithAWarning) {
  Transform flat = translated(2, 0, 0);
  flat.m[2][2] = 0.0f;
  flat.m[1][1] = 0.0f;
  scene.update_instance(right, {large_mesh, flat, {}, 2, "Flat"});
  scene.ensure_prepared();
  EXPECT_EQ(hit_instance(scene, 2, 0), -1);
  bool warned = false;
  for (const std::string& w : scene.warnings()) warned |= w.find("'Flat'") != std::string::npos;
  EXPECT_TRUE(warned);
  scene.update_instance(right, {large_mesh, translated(2, 0, 0), {}, 2, "Flat"});
  scene.ensure_prepared();
  EXPECT_EQ(hit_instance(scene, 2, 0), int(right));
}

TEST_F(TwoQuads, CameraWorldLightAndMaterialEditsKeepTheBvh) {
  const EmbreeScene* bvh = scene.embree_if_prepared();
  const uint64_t builds = bvh->mesh_builds(), commits = bvh->top_commits();
  scene.set_camera(top_camera(16));
  scene.set_world({Rgb(0.5f), 2.0f});
  LightDesc sun;
  sun.type = LightType::Sun;
  const uint32_t light = scene.add_light(sun);
  sun.energy = 3.0f;
  scene.replace_light(light, sun);
  const uint32_t material = scene.add_material(lambert(0.5f));
  scene.replace_material(material, lambert(0.25f));
  scene.remove_light(light);
  scene.ensure_prepared();
  EXPECT_EQ(scene.embree_if_prepared(), bvh);
  EXPECT_EQ(bvh->mesh_builds(), builds);
  EXPECT_EQ(bvh->top_commits(), commits);
  EXPECT_EQ(scene.camera().width(), 16);
  EXPECT_EQ(scene.num_lights(), 0u);
  EXPECT_THROW(scene.replace_light(0, sun), InputError);
}

DenseSpectrum flat_spectrum(float value) {
  DenseSpectrum s;
  for (int i = 0; i < DenseSpectrum::size(); ++i) s[i] = value;
  return s;
}

Material spectral_lambert(Scene& scene, float value) {
  Material m;
  m.elements.push_back(DiffuseElement{Tint{Rgb(1.0f), scene.add_spectrum(flat_spectrum(value))}});
  return m;
}

const DiffuseElement& first_diffuse(const Scene& scene, uint32_t instance) {
  return std::get<DiffuseElement>(scene.instances()[instance].material(0)->elements.front());
}

TEST_F(TwoQuads, ReplacedMaterialsLeaveNoSpectraBehindAndOthersKeepTheirs) {
  const uint32_t a = scene.add_material(spectral_lambert(scene, 0.1f));
  const uint32_t b = scene.add_material(spectral_lambert(scene, 0.7f));
  for (int i = 0; i < 50; ++i) scene.replace_material(a, spectral_lambert(scene, 0.01f * float(i)));
  EXPECT_EQ(scene.spectra_table_size(), 2u);  // one per material, not one per edit
  scene.update_instance(left, {small_mesh, translated(-2, 0, 0), {int32_t(a)}, 1});
  scene.update_instance(right, {large_mesh, translated(2, 0, 0), {int32_t(b)}, 2});
  RenderSettings settings;
  scene.prepare_shading(settings);
  EXPECT_FLOAT_EQ(scene.spectra()[size_t(first_diffuse(scene, left).albedo.spectrum)][100], 0.49f);
  EXPECT_FLOAT_EQ(scene.spectra()[size_t(first_diffuse(scene, right).albedo.spectrum)][100], 0.7f);
}

// The scene after a series of edits renders exactly as a scene built in its final state.
TEST(SceneEdits, AnEditedSceneRendersAsAFreshBuild) {
  Quad ground(4.0f), tile(0.5f), other(0.75f);
  LightDesc sun;
  sun.type = LightType::Sun;
  sun.energy = 2.0f;
  sun.world_from_light.m[1][1] = std::cos(0.5f);
  sun.world_from_light.m[1][2] = -std::sin(0.5f);
  sun.world_from_light.m[2][1] = std::sin(0.5f);
  sun.world_from_light.m[2][2] = std::cos(0.5f);
  RenderSettings settings;
  settings.samples = 2;

  Scene edited;
  const uint32_t g = edited.add_mesh("ground", ground.arrays());
  const uint32_t t = edited.add_mesh("tile", tile.arrays());
  const uint32_t grey = edited.add_material(lambert(0.5f));
  const uint32_t red = edited.add_material(lambert(0.9f));
  edited.add_instance({g, Transform{}, {int32_t(grey)}, 1});
  const uint32_t moving = edited.add_instance({t, translated(1, 1, 0.5f), {int32_t(red)}, 2});
  const uint32_t doomed = edited.add_instance({t, translated(-1, 1, 0.5f), {int32_t(red)}, 3});
  edited.add_light(sun);
  edited.set_world({Rgb(0.1f), 1.0f});
  edited.set_camera(top_camera(24));
  render(edited, settings);  // prepared; now edit it
  edited.set_instance_transform(moving, translated(-1, -1, 1.0f));
  edited.remove_instance(doomed);
  edited.replace_mesh(t, "other", other.arrays());
  edited.replace_material(red, lambert(0.3f));
  sun.energy = 4.0f;
  edited.replace_light(0, sun);
  const RenderResult after = render(edited, settings);

  Scene fresh;
  const uint32_t fg = fresh.add_mesh("ground", ground.arrays());
  const uint32_t ft = fresh.add_mesh("other", other.arrays());
  const uint32_t fgrey = fresh.add_material(lambert(0.5f));
  const uint32_t fred = fresh.add_material(lambert(0.3f));
  fresh.add_instance({fg, Transform{}, {int32_t(fgrey)}, 1});
  fresh.add_instance({ft, translated(-1, -1, 1.0f), {int32_t(fred)}, 2});
  fresh.add_light(sun);
  fresh.set_world({Rgb(0.1f), 1.0f});
  fresh.set_camera(top_camera(24));
  const RenderResult expected = render(fresh, settings);
  ASSERT_EQ(after.passes.combined.size(), expected.passes.combined.size());
  for (size_t i = 0; i < after.passes.combined.size(); ++i) ASSERT_EQ(after.passes.combined[i], expected.passes.combined[i]) << i;
}

}  // namespace
}  // namespace morpho
