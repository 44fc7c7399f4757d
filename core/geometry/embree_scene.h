// The one place that talks to Embree 3 (shared/TOOLCHAIN.md: Embree 4 changes the intersect
// signatures, so every call lives here). RAII over the device, one prototype scene per mesh and
// a top-level scene of instances (Embree 3 has one instance level).
//
// Edits keep what they do not touch: moving an instance changes its transform and re-commits
// only the top-level scene (a BVH over the instances); replacing a mesh rebuilds that mesh's
// BVH alone. Edits must not overlap with ray queries (the render session pauses for them).
#pragma once

#include <embree3/rtcore.h>

#include <cstdint>
#include <string>
#include <vector>

#include "base/math.h"
#include "geometry/mesh.h"

namespace morpho {

struct Ray {
  Vec3 origin;
  Vec3 direction;  // need not be normalised; t is in units of |direction|
  float t_min = 0.0f;
  float t_max = 1e30f;
};

struct Hit {
  float t = 0.0f;
  uint32_t instance = kInvalid;
  uint32_t triangle = kInvalid;
  float u = 0.0f, v = 0.0f;  // barycentrics: p = (1-u-v) p0 + u p1 + v p2
  bool valid() const { return instance != kInvalid; }
  static constexpr uint32_t kInvalid = 0xffffffffu;
};

struct InstanceGeometry {
  uint32_t mesh = 0;
  Transform world_from_object;
};

class EmbreeScene {
 public:
  // Builds the BVHs; throws InputError when Embree reports an error.
  EmbreeScene(const std::vector<const TriangleMesh*>& meshes, const std::vector<InstanceGeometry>& instances);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Incremental edits; each takes effect at the next commit(). Instance ids are the ids the
  // constructor was given (the index in `instances`) or that set_instance() created.
  void set_mesh(uint32_t mesh, const TriangleMesh* triangles);  // (re)builds that mesh's BVH; null removes it
  void set_instance(uint32_t instance, uint32_t mesh, const Transform& world_from_object);
  void remove_instance(uint32_t instance);
  void commit();  // rebuilds the top-level BVH over the instances
  // Mesh BVHs built since construction (constructor included): tells a test what an edit rebuilt.
  uint64_t mesh_builds() const { return mesh_builds_; }
  uint64_t top_commits() const { return top_commits_; }

  bool intersect(const Ray& ray, Hit& hit) const;
  bool occluded(const Ray& ray) const;
  // Eight coherent rays at once (primary rays); active[i] false skips ray i.
  void intersect8(const Ray* rays, const bool* active, Hit* hits) const;

  // Reference loops for the ray benchmark: raw rtcIntersect1 / rtcIntersect8 (coherent packets,
  // count rounded down to a multiple of 8) / rtcOccluded1 over the rays, results discarded.
  void bare_intersect1(const Ray* rays, size_t count) const;
  void bare_intersect8(const Ray* rays, size_t count) const;
  void bare_occluded1(const Ray* rays, size_t count) const;

 private:
  void check(const char* what) const;
  RTCScene build_prototype(const TriangleMesh& mesh);
  void attach_instance(uint32_t instance, uint32_t mesh, const Transform& world_from_object);

  RTCDevice device_ = nullptr;
  RTCScene top_ = nullptr;
  std::vector<RTCScene> prototypes_;
  // Per instance id: its Embree instance geometry (retained; null when absent), mesh and transform.
  std::vector<RTCGeometry> instance_geometry_;
  std::vector<uint32_t> instance_mesh_;
  std::vector<Transform> instance_transform_;
  uint64_t mesh_builds_ = 0, top_commits_ = 0;
  mutable std::string last_error_;
};

}  // namespace morpho
