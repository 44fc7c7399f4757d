// surface_point_from_hit sets a static instance's hit up in SSE registers (the hit set-up is the
// largest single part of a diffuse room's shading); it must give the scalar set-up's floats bit
// for bit, signed zeros included, or the pinned path images would move. Checked on every
// triangle of smooth and flat meshes under a rotated, scaled, shifted placement and the identity,
// with corner normals that are degenerate, non-finite or point against the face, degenerate
// triangles, both faces, a material with a program (sd->N and the edges are stored) and the
// shadow terminator offset.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "render/scene.h"
#include "render/scene_test_util.h"
#include "render/surface_point.h"
#include "shading/material_inputs.h"

namespace morpho {
namespace {

uint32_t bits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

void expect_bits(Vec3 a, Vec3 b, const char* what, int hit) {
  EXPECT_EQ(bits(a.x), bits(b.x)) << what << ".x, hit " << hit;
  EXPECT_EQ(bits(a.y), bits(b.y)) << what << ".y, hit " << hit;
  EXPECT_EQ(bits(a.z), bits(b.z)) << what << ".z, hit " << hit;
}

// A bumpy open grid of n x n quads with corner normals (some zero, one infinite, some flipped)
// and a degenerate triangle, and a flat grid without normals.
struct Grid {
  std::vector<float> vertices, normals;
  std::vector<uint32_t> triangles;
  Grid(int n, bool with_normals, std::mt19937& rng) {
    std::uniform_real_distribution<float> jitter(-0.3f, 0.3f);
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        vertices.push_back(float(i) / float(n) * 2.0f - 1.0f);
        vertices.push_back(float(j) / float(n) * 2.0f - 1.0f);
        vertices.push_back(with_normals ? jitter(rng) : 0.0f);
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n) + 2, d = a + uint32_t(n) + 1;
        for (uint32_t v : {a, b, c, a, c, d}) triangles.push_back(v);
      }
    for (uint32_t v : {0u, 0u, 1u}) triangles.push_back(v);  // degenerate: no shading point
    if (!with_normals) return;
    const size_t corners = triangles.size();
    for (size_t k = 0; k < corners; ++k) {
      Vec3 nrm = normalize(Vec3(jitter(rng), jitter(rng), 1.0f));
      if (k % 17 == 0) nrm = Vec3(0.0f);          // degenerate corner
      if (k % 23 == 0) nrm = -nrm;                // against the face
      if (k == 40) nrm.x = std::numeric_limits<float>::infinity();
      normals.insert(normals.end(), {nrm.x, nrm.y, nrm.z});
    }
    for (int c = 0; c < 9; ++c) normals[9 * 5 + size_t(c)] = 0.0f;  // a triangle whose normals all vanish
  }
  MeshArrays arrays() const {
    MeshArrays a;
    a.vertices = vertices.data();
    a.num_vertices = uint32_t(vertices.size() / 3);
    a.triangles = triangles.data();
    a.num_triangles = uint32_t(triangles.size() / 3);
    a.corner_normals = normals.empty() ? nullptr : normals.data();
    return a;
  }
};

TEST(SurfacePointFromHit, StaticInstancesGiveTheScalarSetUpBitForBit) {
  std::mt19937 rng(7);
  const Grid smooth(6, true, rng), flat(5, false, rng);
  Scene scene;
  const uint32_t smooth_mesh = scene.add_mesh("smooth", smooth.arrays());
  const uint32_t flat_mesh = scene.add_mesh("flat", flat.arrays());
  Material textured = test::lambert(0.5f);
  textured.program = std::make_shared<MaterialProgram>();  // sd->N and the edges are stored for it
  const int32_t plain = int32_t(scene.add_material(test::lambert(0.5f))), program = int32_t(scene.add_material(textured));
  Transform placed = test::turn_z(0.7f, {0.3f, -1.2f, 2.5f});
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) placed.m[i][j] *= i == 2 ? -1.5f : 0.8f;  // scaled, mirrored in z
  placed.m[2][0] = 0.25f;                                                 // and sheared
  for (const auto& [mesh, xf, material, offset] :
       {std::tuple{smooth_mesh, placed, plain, 0.1f}, std::tuple{smooth_mesh, Transform(), program, 0.1f},
        std::tuple{smooth_mesh, placed, program, 0.0f}, std::tuple{flat_mesh, Transform(), plain, 0.1f},
        std::tuple{flat_mesh, placed, program, 0.1f}}) {
    InstanceDesc inst;
    inst.mesh = mesh;
    inst.world_from_object = xf;
    inst.materials = {material};
    inst.terminator_offset = offset;
    scene.add_instance(inst);
  }
  CameraDesc camera;
  camera.world_from_camera.m[2][3] = 5.0f;
  scene.set_camera(camera);
  scene.prepare();

  std::uniform_real_distribution<float> unit(0.0f, 1.0f), dir(-1.0f, 1.0f);
  int shaded = 0, rejected = 0, back = 0, flipped_ns = 0, checked = 0;
  for (uint32_t i = 0; i < scene.instances().size(); ++i) {
    const PreparedInstance& inst = scene.instances()[i];
    ASSERT_FALSE(inst.moves());
    for (uint32_t tri = 0; tri < inst.mesh->num_triangles(); ++tri)
      for (int k = 0; k < 6; ++k) {
        Hit hit;
        hit.instance = i;
        hit.triangle = tri;
        hit.u = k == 0 ? 0.0f : unit(rng) * 0.5f;
        hit.v = k == 0 ? 0.0f : unit(rng) * 0.5f;
        hit.t = 1.0f;
        Ray ray;
        ray.origin = {dir(rng), dir(rng), dir(rng)};
        ray.direction = k == 1 ? Vec3(0.0f) : Vec3(dir(rng), dir(rng), dir(rng)) * 3.0f;  // unnormalised, once zero
        SurfacePoint a, b;
        const bool ok_a = surface_point_from_hit(scene, ray, hit, a);
        const bool ok_b = surface_point_from_triangle(scene, ray, hit, b);
        ASSERT_EQ(ok_a, ok_b) << "instance " << i << " triangle " << tri;
        ++checked;
        if (!ok_b) {
          ++rejected;
          continue;
        }
        ++shaded;
        back += !b.front;
        flipped_ns += dot(b.ns, b.ng) < 0.999f;
        expect_bits(a.p, b.p, "p", checked);
        expect_bits(a.ng, b.ng, "ng", checked);
        expect_bits(a.ns, b.ns, "ns", checked);
        expect_bits(a.wo, b.wo, "wo", checked);
        expect_bits(a.p_shadow, b.p_shadow, "p_shadow", checked);
        EXPECT_EQ(a.front, b.front);
        EXPECT_EQ(a.bumped, b.bumped);
        EXPECT_EQ(bits(a.offset), bits(b.offset));
        EXPECT_EQ(a.material, b.material);
        EXPECT_EQ(a.instance, b.instance);
        EXPECT_EQ(a.triangle, b.triangle);
        EXPECT_EQ(bits(a.u), bits(b.u));
        EXPECT_EQ(bits(a.v), bits(b.v));
        if (b.material->program) {
          expect_bits(a.n_interpolated, b.n_interpolated, "n_interpolated", checked);
          expect_bits(a.edge1, b.edge1, "edge1", checked);
          expect_bits(a.edge2, b.edge2, "edge2", checked);
        }
      }
  }
  // Every branch was reached: both faces, shading normals turned, degenerate triangles rejected.
  EXPECT_GT(shaded, 1000);
  EXPECT_GT(back, 200);
  EXPECT_GT(flipped_ns, 50);
  EXPECT_EQ(rejected, 5 * 6);  // the degenerate triangle of each instance
}

}  // namespace
}  // namespace morpho
