#include "geometry/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "base/error.h"
#include "base/limits.h"

namespace morpho {

namespace {

bool within_limits(Vec3 p) {
  return std::abs(p.x) <= limits::kMaxCoordinate && std::abs(p.y) <= limits::kMaxCoordinate &&
         std::abs(p.z) <= limits::kMaxCoordinate;
}

}  // namespace

void TriangleMesh::check_indices() const {
  if (arrays_.num_triangles > 0 && (arrays_.vertices == nullptr || arrays_.triangles == nullptr)) {
    throw InputError("mesh '" + name_ + "': missing vertex or triangle array");
  }
  uint32_t largest = 0;
  const uint64_t n = 3ull * arrays_.num_triangles;
  for (uint64_t i = 0; i < n; ++i) largest = std::max(largest, arrays_.triangles[i]);  // vectorises; one pass
  if (n == 0 || largest < arrays_.num_vertices) return;
  for (uint64_t i = 0; i < n; ++i) {
    if (arrays_.triangles[i] >= arrays_.num_vertices) {
      throw InputError("mesh '" + name_ + "': triangle " + std::to_string(i / 3) + " uses vertex index " +
                       std::to_string(arrays_.triangles[i]) + " but the mesh has " +
                       std::to_string(arrays_.num_vertices) + " vertices (were its arrays changed after add_mesh?)");
    }
  }
}

TriangleMesh::TriangleMesh(std::string name, const MeshArrays& arrays) : name_(std::move(name)), arrays_(arrays) {
  check_indices();
  // The render UV map doubles as the default "$uv" attribute (Texture Coordinate > UV).
  bool has_default_uv = false;
  for (const MeshAttribute& a : arrays_.attributes) {
    if (a.components < 1 || a.components > 4 || a.data == nullptr) {
      throw InputError("mesh '" + name_ + "': attribute '" + a.name + "' must have 1 to 4 components");
    }
    has_default_uv |= a.name == "$uv";
  }
  if (arrays_.corner_uvs && !has_default_uv) arrays_.attributes.push_back({"$uv", 2, arrays_.corner_uvs});
  // Vertices beyond +-kMaxCoordinate become NaN in Embree's copy, so Embree drops their
  // triangles as it drops NaN ones (a ray from 1e30 fails Embree's validity checks).
  bool huge = false;
  for (uint64_t i = 0; i < 3ull * arrays_.num_vertices && !huge; ++i) {
    huge = std::isfinite(arrays_.vertices[i]) && std::abs(arrays_.vertices[i]) > limits::kMaxCoordinate;
  }
  if ((!arrays_.vertices_padded || huge) && arrays_.num_vertices > 0) {
    padded_vertices_.resize(3 * size_t(arrays_.num_vertices) + 1);
    std::memcpy(padded_vertices_.data(), arrays_.vertices, 3 * sizeof(float) * arrays_.num_vertices);
    if (huge) {
      for (size_t v = 0; v < arrays_.num_vertices; ++v) {
        float* p = &padded_vertices_[3 * v];
        if (!within_limits({p[0], p[1], p[2]})) p[0] = p[1] = p[2] = std::numeric_limits<float>::quiet_NaN();
      }
    }
  }

  if (arrays_.motion_vertices != nullptr || arrays_.motion_steps != 0) {
    if (arrays_.motion_vertices == nullptr || arrays_.motion_steps < 2 || arrays_.motion_steps > limits::kMaxMotionKeys) {
      throw InputError("mesh '" + name_ + "': motion vertices need 2 to " + std::to_string(limits::kMaxMotionKeys) +
                       " steps (got " + std::to_string(arrays_.motion_steps) + ")");
    }
    if (!arrays_.motion_vertices_padded && arrays_.num_vertices > 0) {
      const size_t count = 3 * size_t(arrays_.num_vertices) * arrays_.motion_steps;
      padded_motion_vertices_.resize(count + 1);
      std::memcpy(padded_motion_vertices_.data(), arrays_.motion_vertices, sizeof(float) * count);
    }
  }

  for (uint32_t t = 0; t < arrays_.num_triangles; ++t) {
    Vec3 p0, p1, p2;
    triangle_vertices(t, p0, p1, p2);
    bool finite = is_finite(p0) && is_finite(p1) && is_finite(p2);
    for (uint32_t step = 0; finite && step < arrays_.motion_steps; ++step) {
      const float time = float(step) / float(arrays_.motion_steps - 1);
      Vec3 q0, q1, q2;
      triangle_vertices_at(t, time, q0, q1, q2);
      finite = is_finite(q0) && is_finite(q1) && is_finite(q2);
    }
    if (!finite) {
      ++validation_.nonfinite_triangles;
    } else if (!within_limits(p0) || !within_limits(p1) || !within_limits(p2)) {
      ++validation_.huge_triangles;
    } else {
      if (!(length(cross(p1 - p0, p2 - p0)) > 0.0f)) ++validation_.degenerate_triangles;
      if (!validation_.has_bounds) validation_.bounds_min = validation_.bounds_max = p0;
      validation_.has_bounds = true;
      for (const Vec3& p : {p0, p1, p2}) {
        validation_.bounds_min = {std::min(validation_.bounds_min.x, p.x), std::min(validation_.bounds_min.y, p.y),
                                  std::min(validation_.bounds_min.z, p.z)};
        validation_.bounds_max = {std::max(validation_.bounds_max.x, p.x), std::max(validation_.bounds_max.y, p.y),
                                  std::max(validation_.bounds_max.z, p.z)};
      }
    }
    if (arrays_.material_indices) validation_.max_material_index = std::max(validation_.max_material_index, arrays_.material_indices[t]);
    if (arrays_.corner_normals) {
      for (int c = 0; c < 3; ++c) {
        const float* n = arrays_.corner_normals + 9 * size_t(t) + 3 * c;
        if (!std::isfinite(n[0]) || !std::isfinite(n[1]) || !std::isfinite(n[2])) {
          ++validation_.nonfinite_normals;
          break;
        }
      }
    }
  }
}

void TriangleMesh::bind_attribute_ids(const std::vector<std::string>& names) {
  attribute_by_id_.assign(names.size(), -1);
  for (size_t id = 0; id < names.size(); ++id) {
    for (size_t a = 0; a < arrays_.attributes.size(); ++a) {
      if (arrays_.attributes[a].name == names[id]) attribute_by_id_[id] = int32_t(a);
    }
  }
}

void TriangleMesh::interpolate(const MeshAttribute& attribute, uint32_t triangle, float u, float v, float out[4]) const {
  const int n = attribute.components;
  const float* c = attribute.data + size_t(triangle) * 3 * size_t(n);
  const float w = 1.0f - u - v;
  out[0] = out[1] = out[2] = 0.0f;
  out[3] = 1.0f;
  for (int i = 0; i < n; ++i) out[i] = w * c[i] + u * c[n + i] + v * c[2 * n + i];
}

Vec2 TriangleMesh::uv(uint32_t triangle, float u, float v) const {
  if (!arrays_.corner_uvs) return {u, v};
  const float* t = arrays_.corner_uvs + 6 * size_t(triangle);
  const float w = 1.0f - u - v;
  return {w * t[0] + u * t[2] + v * t[4], w * t[1] + u * t[3] + v * t[5]};
}

}  // namespace morpho
