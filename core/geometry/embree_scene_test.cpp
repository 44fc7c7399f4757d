#include "geometry/embree_scene.h"

#include <gtest/gtest.h>

#include "base/error.h"
#include "geometry/ray_packet.h"

namespace morpho {
namespace {

// Eight rays in the packet's rows (geometry/ray_packet.h).
RayPacket8 packet_of(const Ray* rays) {
  RayPacket8 packet;
  for (int k = 0; k < 8; ++k) packet.set(k, rays[k]);
  return packet;
}

// A unit right triangle in the z = 0 plane: (0,0,0), (1,0,0), (0,1,0).
struct TriangleFixture {
  std::vector<float> vertices{0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<uint32_t> triangles{0, 1, 2};
  TriangleMesh mesh() const {
    MeshArrays a;
    a.vertices = vertices.data();
    a.num_vertices = 3;
    a.triangles = triangles.data();
    a.num_triangles = 1;
    return TriangleMesh("tri", a);
  }
};

TEST(EmbreeScene, HitDistanceAndBarycentrics) {
  TriangleFixture f;
  TriangleMesh mesh = f.mesh();
  EmbreeScene scene({&mesh}, {{0, Transform{}}});
  Hit hit;
  ASSERT_TRUE(scene.intersect({{0.25f, 0.5f, 2.0f}, {0, 0, -1}}, hit));
  EXPECT_NEAR(hit.t, 2.0f, 1e-6f);
  EXPECT_NEAR(hit.u, 0.25f, 1e-6f);  // p = (1-u-v) p0 + u p1 + v p2
  EXPECT_NEAR(hit.v, 0.5f, 1e-6f);
  EXPECT_EQ(hit.instance, 0u);
  EXPECT_EQ(hit.triangle, 0u);
  EXPECT_FALSE(scene.intersect({{0.8f, 0.8f, 2.0f}, {0, 0, -1}}, hit));  // outside the hypotenuse
  EXPECT_FALSE(scene.intersect({{0.25f, 0.25f, 2.0f}, {0, 0, 1}}, hit));  // pointing away
}

TEST(EmbreeScene, InstancesUseTheirTransformAndIndex) {
  TriangleFixture f;
  TriangleMesh mesh = f.mesh();
  Transform moved;  // translate by (10, 0, -3), scale x by 2
  moved.m[0][0] = 2.0f;
  moved.m[0][3] = 10.0f;
  moved.m[2][3] = -3.0f;
  EmbreeScene scene({&mesh}, {{0, Transform{}}, {0, moved}});
  Hit hit;
  ASSERT_TRUE(scene.intersect({{11.0f, 0.25f, 5.0f}, {0, 0, -1}}, hit));
  EXPECT_EQ(hit.instance, 1u);
  EXPECT_NEAR(hit.t, 8.0f, 1e-5f);
  EXPECT_NEAR(hit.u, 0.5f, 1e-5f);  // x = 11 is halfway along the scaled edge
}

// A mesh used once by a static instance goes into the top-level BVH as world-space triangles
// (flattened); shared meshes stay instanced. Hits must name the same instance, triangle and
// barycentrics either way, single rays and packets alike.
TEST(EmbreeScene, FlattenedAndInstancedObjectsReportTheirOwnInstance) {
  TriangleFixture f;
  TriangleMesh shared = f.mesh(), single = f.mesh();
  Transform moved;  // translate by (10, 0, -3), scale x by 2
  moved.m[0][0] = 2.0f;
  moved.m[0][3] = 10.0f;
  moved.m[2][3] = -3.0f;
  Transform beside;
  beside.m[0][3] = -10.0f;
  EmbreeScene scene({&shared, &single}, {{0, Transform{}}, {1, moved}, {0, beside}});
  Ray rays[8];
  bool active[8];
  for (int i = 0; i < 8; ++i) {
    rays[i] = i % 2 ? Ray{{11.0f, 0.25f, 5.0f}, {0, 0, -1}} : Ray{{-9.75f, 0.5f, 2.0f}, {0, 0, -1}};
    active[i] = true;
  }
  Hit hit;
  ASSERT_TRUE(scene.intersect(rays[1], hit));
  EXPECT_EQ(hit.instance, 1u);  // the flattened one, through its world-space copy
  EXPECT_NEAR(hit.t, 8.0f, 1e-5f);
  EXPECT_NEAR(hit.u, 0.5f, 1e-5f);
  EXPECT_NEAR(hit.v, 0.25f, 1e-5f);
  ASSERT_TRUE(scene.intersect(rays[0], hit));
  EXPECT_EQ(hit.instance, 2u);  // the second user of the shared mesh
  EXPECT_NEAR(hit.u, 0.25f, 1e-5f);
  EXPECT_NEAR(hit.v, 0.5f, 1e-5f);
  Hit packet[8];
  scene.intersect8(packet_of(rays), active, packet);
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(packet[i].valid()) << i;
    EXPECT_EQ(packet[i].instance, i % 2 ? 1u : 2u) << i;
  }
  EXPECT_TRUE(scene.occluded({{11.0f, 0.25f, 5.0f}, {0, 0, -1}}));
  EXPECT_FALSE(scene.occluded({{12.5f, 0.75f, 5.0f}, {0, 0, -1}}));  // outside the scaled hypotenuse
}

// Edits keep the flattening rule of a fresh build: moving a flattened object re-flattens it
// (its world-space triangles follow), a second user of its mesh turns both into instances of one
// mesh BVH, and removing that user flattens it again; replacing its mesh re-flattens.
TEST(EmbreeScene, EditsReflattenOrInstanceAFlattenedObject) {
  TriangleFixture f;
  TriangleMesh mesh = f.mesh();
  Transform right;
  right.m[0][3] = 10.0f;
  EmbreeScene scene({&mesh}, {{0, Transform{}}});
  EXPECT_EQ(scene.mesh_builds(), 0u);  // flattened: no mesh BVH
  Hit hit;
  scene.set_instance(0, 0, right);
  scene.commit();
  EXPECT_FALSE(scene.intersect({{0.25f, 0.5f, 2.0f}, {0, 0, -1}}, hit));  // not left where it was baked
  ASSERT_TRUE(scene.intersect({{10.25f, 0.5f, 2.0f}, {0, 0, -1}}, hit));
  EXPECT_EQ(hit.instance, 0u);
  EXPECT_NEAR(hit.u, 0.25f, 1e-6f);
  EXPECT_EQ(scene.mesh_builds(), 0u);

  scene.set_instance(1, 0, Transform{});  // a second user: both instanced
  scene.commit();
  EXPECT_EQ(scene.mesh_builds(), 1u);
  ASSERT_TRUE(scene.intersect({{10.25f, 0.5f, 2.0f}, {0, 0, -1}}, hit));
  EXPECT_EQ(hit.instance, 0u);
  ASSERT_TRUE(scene.intersect({{0.25f, 0.5f, 2.0f}, {0, 0, -1}}, hit));
  EXPECT_EQ(hit.instance, 1u);
  scene.set_instance(0, 0, Transform{});  // instanced now: a move is a new transform
  scene.commit();
  EXPECT_FALSE(scene.intersect({{10.25f, 0.5f, 2.0f}, {0, 0, -1}}, hit));
  EXPECT_EQ(scene.mesh_builds(), 1u);

  scene.remove_instance(1);  // the only user again: flattened where it now is
  scene.set_instance(0, 0, right);
  scene.commit();
  ASSERT_TRUE(scene.intersect({{10.25f, 0.5f, 2.0f}, {0, 0, -1}}, hit));
  EXPECT_EQ(hit.instance, 0u);
  EXPECT_FALSE(scene.intersect({{0.25f, 0.5f, 2.0f}, {0, 0, -1}}, hit));

  TriangleFixture g;
  g.vertices = {0, 0, 0, 3, 0, 0, 0, 3, 0};
  TriangleMesh bigger = g.mesh();
  scene.set_mesh(0, &bigger);  // re-flattened with the new triangles, at the same place
  scene.commit();
  ASSERT_TRUE(scene.intersect({{12.0f, 0.5f, 2.0f}, {0, 0, -1}}, hit));
  EXPECT_EQ(hit.instance, 0u);
  EXPECT_EQ(scene.mesh_builds(), 1u);
}

TEST(EmbreeScene, OccludedRespectsTMax) {
  TriangleFixture f;
  TriangleMesh mesh = f.mesh();
  EmbreeScene scene({&mesh}, {{0, Transform{}}});
  EXPECT_TRUE(scene.occluded({{0.2f, 0.2f, 1.0f}, {0, 0, -1}, 0.0f, 2.0f}));
  EXPECT_FALSE(scene.occluded({{0.2f, 0.2f, 1.0f}, {0, 0, -1}, 0.0f, 0.5f}));
}

TEST(EmbreeScene, PacketMatchesSingleRays) {
  TriangleFixture f;
  TriangleMesh mesh = f.mesh();
  EmbreeScene scene({&mesh}, {{0, Transform{}}});
  Ray rays[8];
  bool active[8];
  Hit packet[8];
  for (int i = 0; i < 8; ++i) {
    rays[i] = {{0.12f * i, 0.3f, 1.0f + i}, {0, 0, -1}};
    active[i] = i != 3;
  }
  scene.intersect8(packet_of(rays), active, packet);
  for (int i = 0; i < 8; ++i) {
    Hit single;
    const bool hit = active[i] && scene.intersect(rays[i], single);
    ASSERT_EQ(packet[i].valid(), hit) << i;
    if (hit) {
      EXPECT_FLOAT_EQ(packet[i].t, single.t);
      EXPECT_FLOAT_EQ(packet[i].u, single.u);
    }
  }
}

TEST(TriangleMesh, RejectsOutOfRangeIndicesAndCountsBadTriangles) {
  std::vector<float> v{0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0, NAN, 0, 0};
  std::vector<uint32_t> bad{0, 1, 7};
  MeshArrays a;
  a.vertices = v.data();
  a.num_vertices = 5;
  a.triangles = bad.data();
  a.num_triangles = 1;
  EXPECT_THROW(TriangleMesh("bad", a), InputError);

  std::vector<uint32_t> tris{0, 1, 2, /*collinear*/ 0, 1, 3, /*NaN*/ 0, 1, 4};
  a.triangles = tris.data();
  a.num_triangles = 3;
  TriangleMesh mesh("mixed", a);
  EXPECT_EQ(mesh.validation().degenerate_triangles, 1u);
  EXPECT_EQ(mesh.validation().nonfinite_triangles, 1u);
  // Embree skips the bad triangles; the good one is still hit, the NaN one never is.
  EmbreeScene scene({&mesh}, {{0, Transform{}}});
  Hit hit;
  ASSERT_TRUE(scene.intersect({{0.2f, 0.2f, 1.0f}, {0, 0, -1}}, hit));
  EXPECT_EQ(hit.triangle, 0u);
}

TEST(EmbreeScene, DeformingMeshesReportTheSameTriangleHitsAsStaticOnes) {
  // A 3 x 2 grid of quads split into triangles in every order Embree's quad pairing must handle:
  // Blender's (two halves in a row, both diagonals, rotated corners), a lone triangle, and an
  // unpaired pair. With identical motion steps the deforming mesh (sent as quads) must report
  // the triangle and barycentrics the static mesh (sent as triangles) does.
  std::vector<float> v;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) v.insert(v.end(), {float(i), float(j), 0.0f});
  auto id = [](int i, int j) { return uint32_t(j * 4 + i); };
  std::vector<uint32_t> tris{
      id(0, 0), id(1, 0), id(1, 1), id(0, 0), id(1, 1), id(0, 1),  // quad, diagonal 00-11
      id(2, 0), id(2, 1), id(1, 1), id(1, 0), id(2, 0), id(1, 1),  // rotated corners
      id(2, 0), id(3, 0), id(2, 1), id(3, 0), id(3, 1), id(2, 1),  // the other diagonal
      id(0, 1), id(1, 1), id(1, 2),                                // a lone triangle
      id(1, 1), id(2, 1), id(2, 2), id(0, 1), id(1, 2), id(0, 2),  // not sharing an edge
      id(1, 1), id(2, 2), id(1, 2), id(2, 1), id(3, 1), id(3, 2), id(2, 1), id(3, 2), id(2, 2)};
  std::vector<float> steps(v);
  steps.insert(steps.end(), v.begin(), v.end());
  MeshArrays a;
  a.vertices = v.data();
  a.num_vertices = 12;
  a.triangles = tris.data();
  a.num_triangles = uint32_t(tris.size() / 3);
  TriangleMesh still("still", a);
  a.motion_vertices = steps.data();
  a.motion_steps = 2;
  TriangleMesh moving("moving", a);
  EmbreeScene flat({&still}, {{0, Transform{}}}), deforming({&moving}, {{0, Transform{}}});
  int hits = 0;
  for (float x = 0.07f; x < 3.0f; x += 0.173f)
    for (float y = 0.05f; y < 2.0f; y += 0.157f) {
      const Ray ray{{x, y, 1.0f}, {0, 0, -1}, 0.0f, 1e30f, 0.3f};
      Hit expected, got;
      ASSERT_EQ(flat.intersect(ray, expected), deforming.intersect(ray, got)) << x << ", " << y;
      if (!expected.valid()) continue;
      ++hits;
      EXPECT_EQ(got.triangle, expected.triangle) << x << ", " << y;
      EXPECT_NEAR(got.u, expected.u, 1e-5f);
      EXPECT_NEAR(got.v, expected.v, 1e-5f);
      EXPECT_NEAR(got.t, expected.t, 1e-6f);
    }
  EXPECT_GT(hits, 150);
  // The packet path converts the same way.
  Ray rays[8];
  bool active[8];
  Hit packet[8];
  for (int i = 0; i < 8; ++i) {
    rays[i] = {{0.3f + 0.33f * i, 1.4f, 1.0f}, {0, 0, -1}};
    active[i] = true;
  }
  deforming.intersect8(packet_of(rays), active, packet);
  for (int i = 0; i < 8; ++i) {
    Hit single;
    ASSERT_TRUE(flat.intersect(rays[i], single));
    EXPECT_EQ(packet[i].triangle, single.triangle);
    EXPECT_NEAR(packet[i].u, single.u, 1e-5f);
  }
}

}  // namespace
}  // namespace morpho
