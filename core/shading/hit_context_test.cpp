// The shader globals of a hit come from the SurfacePoint alone (surface_point_from_hit looks the
// triangle up once per hit): on a moving, deforming, smooth-shaded quad hit from both sides at
// several ray times they hold exactly what the triangle at the ray's time gives (Cycles' sd->N
// flipped with the face, the barycentric gradients over the world-space corners), and the
// gradients are what their name says (du/dp . (p1 - p0) = 1, du/dp . (p2 - p0) = 0, ...).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "render/scene.h"
#include "render/scene_test_util.h"
#include "render/surface_point.h"
#include "shading/hit_context.h"
#include "shading/material_inputs.h"

namespace morpho {
namespace {

using test::turn_z;

void expect_same(Vec3 a, Vec3 b, const char* what) {
  EXPECT_EQ(a.x, b.x) << what;
  EXPECT_EQ(a.y, b.y) << what;
  EXPECT_EQ(a.z, b.z) << what;
}

TEST(ShaderGlobalsFromHit, HoldWhatTheTriangleAtTheRayTimeGivesOnBothFaces) {
  // A quad x, y in [-1, 1] at z = 0 (normal +Z), deformed over three steps, its corner normals
  // tilted apart so the interpolated normal differs from the face's.
  const std::vector<float> vertices{-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  std::vector<float> motion;
  for (float dz : {0.0f, 0.2f, 0.4f})
    for (int v = 0; v < 4; ++v) {
      motion.push_back(vertices[3 * v] * (1.0f + dz));
      motion.push_back(vertices[3 * v + 1]);
      motion.push_back(vertices[3 * v + 2] + dz * float(v % 2));
    }
  const std::vector<uint32_t> triangles{0, 1, 2, 0, 2, 3};
  const std::vector<float> normals{-0.4f, -0.3f, 1, 0.4f, -0.3f, 1, 0.4f, 0.3f, 1,
                                   -0.4f, -0.3f, 1, 0.4f, 0.3f, 1,  -0.4f, 0.3f, 1};
  MeshArrays a;
  a.vertices = vertices.data();
  a.num_vertices = 4;
  a.triangles = triangles.data();
  a.num_triangles = 2;
  a.corner_normals = normals.data();
  a.motion_vertices = motion.data();
  a.motion_steps = 3;
  Scene scene;
  InstanceDesc inst;
  inst.mesh = scene.add_mesh("quad", a);
  // A material with a program (an empty one: only its presence matters here), as shader globals
  // are built only for those.
  Material textured = test::lambert(0.5f);
  textured.program = std::make_shared<MaterialProgram>();
  inst.materials = {int32_t(scene.add_material(textured))};
  inst.motion = {turn_z(0.0f, {0, 0, 0}), turn_z(0.3f, {0.1f, 0, 0}), turn_z(0.6f, {0.2f, 0.1f, 0})};
  scene.add_instance(inst);
  CameraDesc camera;  // for the footprint only
  camera.projection = Projection::Orthographic;
  camera.world_from_camera.m[2][3] = 5.0f;
  scene.set_camera(camera);
  scene.prepare();

  int hits[2] = {0, 0};
  float tilt = 0.0f;  // the largest 1 - cos between sd->N and Ng: the normals are not the face's
  for (float side : {1.0f, -1.0f})
    for (float time : {0.0f, 0.3f, 0.5f, 0.9f})
      for (float x : {-0.5f, 0.1f, 0.6f}) {
        Ray ray;
        ray.origin = {x, 0.2f, 4.0f * side};
        ray.direction = {0.05f, -0.02f, -side};
        ray.time = time;
        Hit hit;
        if (!scene.embree().intersect(ray, hit)) continue;
        SurfacePoint sp;
        ASSERT_TRUE(surface_point_from_hit(scene, ray, hit, sp));
        const ShaderGlobals c = shader_globals_from_hit(scene, ray, sp, side < 0.0f);
        ++hits[side > 0.0f];
        EXPECT_EQ(c.backfacing, side < 0.0f);
        EXPECT_EQ(c.triangle, hit.triangle);
        EXPECT_EQ(c.u, hit.u);
        EXPECT_EQ(c.v, hit.v);
        EXPECT_EQ(c.mesh, scene.instances()[hit.instance].mesh);

        // The reference: the triangle at the ray's time, looked up again (as shading did before
        // the SurfacePoint carried it).
        const PreparedInstance& prepared = scene.instances()[hit.instance];
        const TriangleAtTime tri = prepared.triangle_at(hit.triangle, ray.time);
        Vec3 n = normalize(tri.normal_to_world(prepared.mesh->shading_normal(hit.triangle, hit.u, hit.v, tri.ng_object)));
        if (side < 0.0f) n = -n;
        expect_same(c.n, n, "sd->N");
        EXPECT_GT(dot(c.n, c.ng), 0.0f);  // on the incoming side with Ng
        tilt = std::max(tilt, 1.0f - dot(c.n, c.ng));
        const Vec3 e1 = tri.p1 - tri.p0, e2 = tri.p2 - tri.p0;
        const Vec3 face = cross(e1, e2);
        expect_same(c.du_dp, cross(e2, face) / dot(face, face), "du/dp");
        expect_same(c.dv_dp, cross(face, e1) / dot(face, face), "dv/dp");
        EXPECT_NEAR(dot(c.du_dp, e1), 1.0f, 1e-5f);
        EXPECT_NEAR(dot(c.du_dp, e2), 0.0f, 1e-5f);
        EXPECT_NEAR(dot(c.dv_dp, e1), 0.0f, 1e-5f);
        EXPECT_NEAR(dot(c.dv_dp, e2), 1.0f, 1e-5f);
      }
  EXPECT_GE(hits[0], 10);
  EXPECT_GE(hits[1], 10);
  EXPECT_GT(tilt, 0.01f);
}

}  // namespace
}  // namespace morpho
