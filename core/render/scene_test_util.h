// Small scenes for the render tests: a square of triangles, a translation, a turn, a Lambertian.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "base/math.h"
#include "geometry/mesh.h"
#include "render/material.h"

namespace morpho::test {

// A square of side 2*half in the z plane, facing +Z; the arrays live as long as the Quad.
struct Quad {
  std::vector<float> vertices;
  std::vector<uint32_t> triangles{0, 1, 2, 0, 2, 3};
  explicit Quad(float half, float z = 0.0f)
      : vertices{-half, -half, z, half, -half, z, half, half, z, -half, half, z} {}
  MeshArrays arrays() const {
    MeshArrays a;
    a.vertices = vertices.data();
    a.num_vertices = 4;
    a.triangles = triangles.data();
    a.num_triangles = 2;
    return a;
  }
};

inline Transform translated(float x, float y, float z) {
  Transform t;
  t.m[0][3] = x;
  t.m[1][3] = y;
  t.m[2][3] = z;
  return t;
}

// A turn by `angle` about Z, then the translation t (motion keys of the motion-blur tests).
inline Transform turn_z(float angle, Vec3 t) {
  Transform m;
  m.m[0][0] = std::cos(angle);
  m.m[0][1] = -std::sin(angle);
  m.m[1][0] = std::sin(angle);
  m.m[1][1] = std::cos(angle);
  m.m[0][3] = t.x;
  m.m[1][3] = t.y;
  m.m[2][3] = t.z;
  return m;
}

inline Material lambert(float albedo) {
  Material m;
  m.elements.push_back(DiffuseElement{Tint{Rgb(albedo)}});
  return m;
}

}  // namespace morpho::test
