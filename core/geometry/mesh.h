// Triangle meshes with per-corner normals and UVs, as Blender's loop triangles give them.
//
// A mesh borrows its arrays (numpy buffers kept alive by the bindings) instead of copying them;
// only the vertex buffer may be copied, because Embree reads 16 bytes at the last vertex of a
// FLOAT3 buffer (shared/TOOLCHAIN.md) and needs that tail to be addressable.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/math.h"
#include "geometry/motion.h"

namespace morpho {

// A named per-corner attribute: UV maps, colour attributes, tangents (x, y, z, sign) and other
// mesh attributes, (num_triangles * 3, components) floats, components 1..4. Names follow the
// add-on's export (docs/ARCHITECTURE.md): Blender's own, plus "$uv" and "$color" for the render
// UV map and colour attribute and "$tangent:<uv map>" for tangents.
struct MeshAttribute {
  std::string name;
  int components = 0;
  const float* data = nullptr;
};

struct MeshArrays {
  const float* vertices = nullptr;          // (num_vertices, 3)
  uint32_t num_vertices = 0;
  const uint32_t* triangles = nullptr;      // (num_triangles, 3) vertex indices
  uint32_t num_triangles = 0;
  const float* corner_normals = nullptr;    // (num_triangles * 3, 3) or null (flat shading)
  const float* corner_uvs = nullptr;        // (num_triangles * 3, 2) or null
  const uint32_t* material_indices = nullptr;  // (num_triangles,) slot per triangle, or null (slot 0)
  bool vertices_padded = false;  // the caller guarantees 4 readable bytes after the last vertex
  // Deformation motion blur: the vertex positions at motion_steps (>= 2) times evenly spaced
  // over the shutter, (motion_steps, num_vertices, 3), step k at time k / (motion_steps - 1).
  // `vertices` stays the pose shown without motion blur. Null: the mesh does not deform.
  const float* motion_vertices = nullptr;
  uint32_t motion_steps = 0;
  bool motion_vertices_padded = false;  // 4 readable bytes after the last step's last vertex
  std::vector<MeshAttribute> attributes;
  // Blender's texture space for Generated coordinates: generated = object position * scale - offset
  // (Cycles' mesh_texture_space: scale = 0.5 / size, offset = location * scale - 0.5).
  bool has_texture_space = false;
  Vec3 texture_space_scale, texture_space_offset;
};

struct MeshValidation {
  uint32_t degenerate_triangles = 0;  // zero area (repeated or collinear vertices)
  uint32_t nonfinite_triangles = 0;   // a NaN/Inf vertex; Embree skips them, we count them
  uint32_t huge_triangles = 0;        // a vertex beyond +-limits::kMaxCoordinate; skipped as well
  uint32_t nonfinite_normals = 0;     // corner normals replaced by the geometric normal
  uint32_t max_material_index = 0;    // the largest slot a triangle uses (0 without indices)
  bool has_bounds = false;            // bounds of the vertices of the triangles Embree keeps
  Vec3 bounds_min, bounds_max;
};

class TriangleMesh {
 public:
  // Throws InputError when an index is out of range (Embree does not check indices).
  TriangleMesh(std::string name, const MeshArrays& arrays);
  // The arrays are borrowed (numpy buffers): before each render the indices are checked again,
  // so an index buffer changed after add_mesh gives an InputError instead of a read out of
  // bounds inside Embree.
  void check_indices() const;

  const std::string& name() const { return name_; }
  const MeshArrays& arrays() const { return arrays_; }
  uint32_t num_triangles() const { return arrays_.num_triangles; }
  const MeshValidation& validation() const { return validation_; }
  // Vertex buffer for Embree: the borrowed one when padded, else an owned padded copy.
  const float* embree_vertices() const { return padded_vertices_.empty() ? arrays_.vertices : padded_vertices_.data(); }
  bool has_motion() const { return arrays_.motion_steps >= 2; }
  uint32_t motion_steps() const { return arrays_.motion_steps; }
  // Step `step` of the motion vertices for Embree (each step's buffer is followed by readable
  // bytes: the next step, or the padding).
  const float* embree_motion_vertices(uint32_t step) const {
    const float* base = padded_motion_vertices_.empty() ? arrays_.motion_vertices : padded_motion_vertices_.data();
    return base + 3 * size_t(step) * arrays_.num_vertices;
  }

  Vec3 vertex(uint32_t index) const {
    const float* p = arrays_.vertices + 3 * size_t(index);
    return {p[0], p[1], p[2]};
  }
  void triangle_vertices(uint32_t triangle, Vec3& p0, Vec3& p1, Vec3& p2) const {
    const uint32_t* t = arrays_.triangles + 3 * size_t(triangle);
    p0 = vertex(t[0]);
    p1 = vertex(t[1]);
    p2 = vertex(t[2]);
  }
  // The corners at a time of the shutter (time in [0, 1]): the motion steps interpolated linearly
  // between the two nearest steps, as Embree interpolates them; the rest pose without motion.
  void triangle_vertices_at(uint32_t triangle, float time, Vec3& p0, Vec3& p1, Vec3& p2) const {
    if (!has_motion()) return triangle_vertices(triangle, p0, p1, p2);
    uint32_t step;
    float t;
    motion_segment(time, arrays_.motion_steps, step, t);
    const uint32_t* c = arrays_.triangles + 3 * size_t(triangle);
    const float* a = arrays_.motion_vertices + 3 * size_t(step) * arrays_.num_vertices;
    const float* b = a + 3 * size_t(arrays_.num_vertices);
    Vec3* out[3] = {&p0, &p1, &p2};
    for (int k = 0; k < 3; ++k) {
      const size_t i = 3 * size_t(c[k]);
      *out[k] = {lerp(t, a[i], b[i]), lerp(t, a[i + 1], b[i + 1]), lerp(t, a[i + 2], b[i + 2])};
    }
  }
  // Interpolated shading normal in object space (not normalised); falls back to `geometric`
  // when the mesh has no normals or they are degenerate.
  Vec3 shading_normal(uint32_t triangle, float u, float v, Vec3 geometric) const {  // inline: once per hit
    if (!arrays_.corner_normals) return geometric;
    const float* n = arrays_.corner_normals + 9 * size_t(triangle);
    const float w = 1.0f - u - v;
    const Vec3 interpolated(w * n[0] + u * n[3] + v * n[6], w * n[1] + u * n[4] + v * n[7],
                            w * n[2] + u * n[5] + v * n[8]);
    const float len2 = dot(interpolated, interpolated);
    // NaN fails the comparison too, so non-finite normals fall back to the geometric one.
    return (len2 > 1e-12f && std::isfinite(len2)) ? interpolated : geometric;
  }
  Vec2 uv(uint32_t triangle, float u, float v) const;
  bool has_normals() const { return arrays_.corner_normals != nullptr; }
  // Corner c (0..2) normal of a triangle, object space, as given (not normalised).
  Vec3 corner_normal(uint32_t triangle, int c) const {
    const float* n = arrays_.corner_normals + 9 * size_t(triangle) + 3 * c;
    return {n[0], n[1], n[2]};
  }
  // Attributes by the scene's attribute ids (bind_attribute_ids); null when the mesh lacks one.
  void bind_attribute_ids(const std::vector<std::string>& names);
  const MeshAttribute* attribute_by_id(int32_t id) const {
    if (id < 0 || size_t(id) >= attribute_by_id_.size() || attribute_by_id_[size_t(id)] < 0) return nullptr;
    return &arrays_.attributes[size_t(attribute_by_id_[size_t(id)])];
  }
  // Barycentric interpolation of an attribute's corners (missing components are 0, alpha 1).
  void interpolate(const MeshAttribute& attribute, uint32_t triangle, float u, float v, float out[4]) const;
  uint32_t material_slot(uint32_t triangle) const {
    return arrays_.material_indices ? arrays_.material_indices[triangle] : 0u;
  }

 private:
  std::string name_;
  MeshArrays arrays_;
  std::vector<float> padded_vertices_;
  std::vector<float> padded_motion_vertices_;
  std::vector<int32_t> attribute_by_id_;
  MeshValidation validation_;
};

}  // namespace morpho
