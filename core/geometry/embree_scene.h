// The one place that talks to Embree 3 (shared/TOOLCHAIN.md: Embree 4 changes the intersect
// signatures, so every call lives here). RAII over the device, one prototype scene per mesh and
// a top-level scene of instances (Embree 3 has one instance level); an object that is the only
// user of its static mesh goes into the top-level scene as world-space triangles instead. Motion blur uses Embree's
// own: time steps on deforming triangle geometry and quaternion-decomposed transforms on moving
// instances, traversed at each ray's time.
//
// Edits keep what they do not touch: moving an instance changes its transform (or motion keys)
// and re-commits only the top-level scene (a BVH over the instances); replacing a mesh rebuilds
// that mesh's BVH alone. A flattened object is re-flattened by an edit (its world-space triangles
// rebuilt), and turns into an instance (or back) when an edit gives its mesh a second user or
// motion, so that an edited scene is laid out as a fresh one built from the same description. Edits must not overlap with ray queries (the render session pauses for
// them).
#pragma once

#include <embree3/rtcore.h>

#include <cstdint>
#include <string>
#include <vector>

#include "base/math.h"
#include "geometry/mesh.h"
#include "geometry/motion.h"

namespace morpho {

struct RayPacket8;  // geometry/ray_packet.h

struct Ray {
  Vec3 origin;
  Vec3 direction;  // need not be normalised; t is in units of |direction|
  float t_min = 0.0f;
  float t_max = 1e30f;
  // Time within the shutter, [0, 1] (motion blur): where moving instances and deforming meshes
  // are. Every ray of a camera sample carries the camera ray's time. 0.5 (the middle of the
  // shutter) is where Cycles puts rays when motion blur is off.
  float time = 0.5f;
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
  const MotionTransform* motion = nullptr;  // keys over the shutter, or null for a static instance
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
  // `motion`: keys over the shutter (copied), or null for a static instance.
  void set_instance(uint32_t instance, uint32_t mesh, const Transform& world_from_object,
                    const MotionTransform* motion = nullptr);
  void remove_instance(uint32_t instance);
  void commit();  // rebuilds the top-level BVH over the instances
  // Mesh BVHs built since construction (constructor included): tells a test what an edit rebuilt.
  uint64_t mesh_builds() const { return mesh_builds_; }
  uint64_t top_commits() const { return top_commits_; }

  bool intersect(const Ray& ray, Hit& hit) const;
  bool occluded(const Ray& ray) const;
  // Eight coherent rays at once (primary rays); active[i] false skips ray i.
  void intersect8(const RayPacket8& rays, const bool* active, Hit* hits) const;

  // Reference loops for the ray benchmark: raw rtcIntersect1 / rtcIntersect8 (coherent packets,
  // count rounded down to a multiple of 8) / rtcOccluded1 over the rays, results discarded.
  void bare_intersect1(const Ray* rays, size_t count) const;
  void bare_intersect8(const Ray* rays, size_t count) const;
  void bare_occluded1(const Ray* rays, size_t count) const;

 private:
  void check(const char* what) const;
  // A deforming mesh goes to Embree as quads: its triangles paired across shared edges (as
  // Blender's quads split into loop triangles), so the motion blur builder, which costs several
  // times a static build per primitive, sees half the primitives. Embree splits quad
  // (v0, v1, v2, v3) into the triangles (v0, v1, v3) and (v2, v3, v1); each half remembers the
  // mesh triangle it is and which quad vertex each of that triangle's corners is.
  struct QuadHalf {
    uint32_t triangle = Hit::kInvalid;
    uint8_t corner[3] = {0, 0, 0};
  };
  struct QuadPair {
    QuadHalf first, second;
  };
  static void pair_triangles(const TriangleMesh& mesh, std::vector<uint32_t>& quads, std::vector<QuadPair>& pairs);
  void to_triangle_hit(Hit& hit) const;  // a quad hit (primID, quad u/v) -> the triangle's
  // A mesh's BVH; a deforming mesh's quads and their halves go to `quads` / `pairs`, which the
  // returned scene shares (they must live as long as it).
  RTCScene build_prototype(const TriangleMesh& mesh, std::vector<uint32_t>& quads, std::vector<QuadPair>& pairs);
  RTCGeometry new_triangle_geometry(const TriangleMesh& mesh, const float* vertices) const;
  void store_instance(uint32_t instance, const Transform& world_from_object, const MotionTransform* motion);
  bool flattened(uint32_t instance) const;  // the only user of a static mesh, not moving
  void place(uint32_t instance);            // (re)builds its geometry: world-space triangles or an instance
  void detach(uint32_t instance);
  void replace_users(uint32_t mesh, uint32_t except);  // re-places users whose placement changed

  RTCDevice device_ = nullptr;
  RTCScene top_ = nullptr;
  std::vector<const TriangleMesh*> meshes_;  // per mesh (the caller's; null: removed)
  std::vector<uint32_t> users_;              // per mesh: instances that use it
  std::vector<RTCScene> prototypes_;         // per mesh: null until an instanced user needs it
  std::vector<std::vector<uint32_t>> quad_indices_;  // per mesh: (Q, 4), empty: triangles
  std::vector<std::vector<QuadPair>> quad_pairs_;     // per mesh
  // Per instance id: its Embree instance geometry (retained; null when absent), mesh, transform
  // and motion keys, and its mesh's quad halves (null: triangles; re-pointed by set_mesh).
  std::vector<RTCGeometry> instance_geometry_;
  std::vector<uint32_t> instance_mesh_;
  std::vector<Transform> instance_transform_;
  std::vector<MotionTransform> instance_motion_;
  std::vector<const std::vector<QuadPair>*> instance_quads_;
  std::vector<char> instance_flat_;                // 1: world-space triangles in the top scene
  std::vector<std::vector<float>> world_vertices_;  // per flattened instance with a transform
  uint64_t mesh_builds_ = 0, top_commits_ = 0;
  mutable std::string last_error_;
};

}  // namespace morpho
