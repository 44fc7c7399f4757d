#include "geometry/embree_scene.h"

#include <cstring>

#include "base/error.h"
#include "geometry/ray_packet.h"

namespace morpho {
namespace {

void embree_error_callback(void* user, RTCError code, const char* message) {
  auto* last_error = static_cast<std::string*>(user);
  *last_error = "Embree error " + std::to_string(int(code)) + ": " + (message ? message : "");
}

void fill_ray(const Ray& r, RTCRay& e) {
  e.org_x = r.origin.x;
  e.org_y = r.origin.y;
  e.org_z = r.origin.z;
  e.dir_x = r.direction.x;
  e.dir_y = r.direction.y;
  e.dir_z = r.direction.z;
  e.tnear = r.t_min;
  e.tfar = r.t_max;
  e.time = r.time;
  e.mask = 0xffffffffu;
  e.id = 0;
  e.flags = 0;
}

void fill_ray(const Ray& r, RTCRayHit& rh) {
  fill_ray(r, rh.ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

void fill_packet(const Ray* rays, const bool* active, RTCRayHit8& rh, int* valid) {
  for (int i = 0; i < 8; ++i) {
    valid[i] = (active == nullptr || active[i]) ? -1 : 0;
    rh.ray.org_x[i] = rays[i].origin.x;
    rh.ray.org_y[i] = rays[i].origin.y;
    rh.ray.org_z[i] = rays[i].origin.z;
    rh.ray.dir_x[i] = rays[i].direction.x;
    rh.ray.dir_y[i] = rays[i].direction.y;
    rh.ray.dir_z[i] = rays[i].direction.z;
    rh.ray.tnear[i] = rays[i].t_min;
    rh.ray.tfar[i] = rays[i].t_max;
    rh.ray.time[i] = rays[i].time;
    rh.ray.mask[i] = 0xffffffffu;
    rh.ray.id[i] = unsigned(i);
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
}

bool is_identity(const Transform& t) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      if (t.m[r][c] != (r == c ? 1.0f : 0.0f)) return false;
  return true;
}

// A flattened instance's hit has no instance ID: its geometry ID is the instance index.
uint32_t instance_of(unsigned inst_id, unsigned geom_id) { return inst_id != RTC_INVALID_GEOMETRY_ID ? inst_id : geom_id; }

}  // namespace

void EmbreeScene::pair_triangles(const TriangleMesh& mesh, std::vector<uint32_t>& quads, std::vector<QuadPair>& pairs) {
  const uint32_t* tri = mesh.arrays().triangles;
  const uint32_t count = mesh.num_triangles();
  quads.clear();
  pairs.clear();
  quads.reserve(4 * size_t(count / 2 + 1));
  pairs.reserve(count / 2 + 1);
  uint32_t t = 0;
  while (t < count) {
    const uint32_t* a = tri + 3 * size_t(t);
    QuadPair pair;
    bool paired = false;
    if (t + 1 < count) {
      // Consecutive triangles sharing an edge, oppositely directed (consistent orientation):
      // a = (p, x, y) up to rotation r, b = (q, y, x) up to rotation s.
      const uint32_t* b = a + 3;
      for (int r = 0; r < 3 && !paired; ++r) {
        const uint32_t p = a[r], x = a[(r + 1) % 3], y = a[(r + 2) % 3];
        for (int s = 0; s < 3 && !paired; ++s) {
          const uint32_t q = b[s];
          if (b[(s + 1) % 3] != y || b[(s + 2) % 3] != x || q == p || q == x || q == y || p == x || p == y) continue;
          quads.insert(quads.end(), {p, x, q, y});
          pair.first.triangle = t;
          pair.first.corner[r] = 0;
          pair.first.corner[(r + 1) % 3] = 1;
          pair.first.corner[(r + 2) % 3] = 3;
          pair.second.triangle = t + 1;
          pair.second.corner[s] = 2;
          pair.second.corner[(s + 1) % 3] = 3;
          pair.second.corner[(s + 2) % 3] = 1;
          paired = true;
        }
      }
    }
    if (paired) {
      t += 2;
    } else {  // alone: the quad (a0, a1, a2, a2), whose second half has no area
      quads.insert(quads.end(), {a[0], a[1], a[2], a[2]});
      pair.first.triangle = t;
      pair.first.corner[0] = 0;
      pair.first.corner[1] = 1;
      pair.first.corner[2] = 3;
      t += 1;
    }
    pairs.push_back(pair);
  }
}

void EmbreeScene::to_triangle_hit(Hit& hit) const {
  const std::vector<QuadPair>* pairs = instance_quads_[hit.instance];
  if (pairs == nullptr) return;
  const QuadPair& pair = (*pairs)[hit.triangle];
  // Weights of the quad's vertices: Embree reports the second half with u = 1 - u', v = 1 - v'.
  float w[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  const bool first = hit.u + hit.v <= 1.0f;
  if (first) {
    w[0] = 1.0f - hit.u - hit.v;
    w[1] = hit.u;
    w[3] = hit.v;
  } else {
    w[2] = hit.u + hit.v - 1.0f;
    w[3] = 1.0f - hit.u;
    w[1] = 1.0f - hit.v;
  }
  const QuadHalf& half = first || pair.second.triangle == Hit::kInvalid ? pair.first : pair.second;
  hit.triangle = half.triangle;
  hit.u = w[half.corner[1]];
  hit.v = w[half.corner[2]];
}

EmbreeScene::EmbreeScene(const std::vector<const TriangleMesh*>& meshes, const std::vector<InstanceGeometry>& instances) {
  // No "threads=N" config: it would cap TBB for the whole process, Blender included.
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw InputError("Embree: could not create a device");
  rtcSetDeviceErrorFunction(device_, embree_error_callback, &last_error_);

  meshes_ = meshes;
  users_.assign(meshes.size(), 0);
  prototypes_.assign(meshes.size(), nullptr);
  quad_indices_.resize(meshes.size());
  quad_pairs_.resize(meshes.size());
  top_ = rtcNewScene(device_);
  // Users first, so that each instance is placed once (flattened or instanced); a mesh's BVH is
  // built when its first instanced user is attached.
  for (size_t i = 0; i < instances.size(); ++i) {
    store_instance(uint32_t(i), instances[i].world_from_object, instances[i].motion);
    instance_mesh_[i] = instances[i].mesh;
    if (instances[i].mesh < meshes.size()) ++users_[instances[i].mesh];
  }
  for (size_t i = 0; i < instances.size(); ++i) place(uint32_t(i));
  commit();
}

EmbreeScene::~EmbreeScene() {
  for (RTCGeometry g : instance_geometry_)
    if (g) rtcReleaseGeometry(g);
  if (top_) rtcReleaseScene(top_);
  for (RTCScene s : prototypes_)
    if (s) rtcReleaseScene(s);
  if (device_) rtcReleaseDevice(device_);
}

RTCGeometry EmbreeScene::new_triangle_geometry(const TriangleMesh& mesh, const float* vertices) const {
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vertices, 0, 3 * sizeof(float),
                             mesh.arrays().num_vertices);
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.arrays().triangles, 0,
                             3 * sizeof(uint32_t), mesh.num_triangles());
  return geometry;
}

RTCScene EmbreeScene::build_prototype(const TriangleMesh& mesh, std::vector<uint32_t>& quads, std::vector<QuadPair>& pairs) {
  RTCGeometry geometry;
  quads.clear();
  pairs.clear();
  if (mesh.has_motion()) {
    // Deformation blur: quads, one vertex buffer per time step; Embree interpolates linearly.
    pair_triangles(mesh, quads, pairs);
    geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_QUAD);
    rtcSetGeometryTimeStepCount(geometry, mesh.motion_steps());
    for (uint32_t step = 0; step < mesh.motion_steps(); ++step) {
      rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, step, RTC_FORMAT_FLOAT3, mesh.embree_motion_vertices(step), 0,
                                 3 * sizeof(float), mesh.arrays().num_vertices);
    }
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, quads.data(), 0, 4 * sizeof(uint32_t),
                               pairs.size());
  } else {
    geometry = new_triangle_geometry(mesh, mesh.embree_vertices());
  }
  rtcCommitGeometry(geometry);
  RTCScene prototype = rtcNewScene(device_);
  rtcAttachGeometryByID(prototype, geometry, 0);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(prototype);
  ++mesh_builds_;
  check("building mesh BVH");
  return prototype;
}

void EmbreeScene::store_instance(uint32_t instance, const Transform& world_from_object, const MotionTransform* motion) {
  if (instance >= instance_geometry_.size()) {
    instance_geometry_.resize(instance + 1, nullptr);
    instance_flat_.resize(instance + 1, 0);
    instance_mesh_.resize(instance + 1, Hit::kInvalid);
    instance_transform_.resize(instance + 1);
    instance_motion_.resize(instance + 1);
    instance_quads_.resize(instance + 1, nullptr);
    world_vertices_.resize(instance + 1);
  }
  instance_transform_[instance] = world_from_object;
  if (motion != &instance_motion_[instance]) instance_motion_[instance] = motion ? *motion : MotionTransform{};
}

// An instance that is the only user of a static mesh and does not move goes into the top scene
// as the triangles themselves, in world space, as Cycles builds non-instanced objects: a ray then
// walks one BVH over all such geometry instead of the top-level BVH and every bottom-level BVH
// whose box it enters (overlapping objects, e.g. a plant's stems, leaves and petals, each cost a
// descent). The same triangles, the same vertex order: hits report the same triangle and
// barycentrics; with the identity transform (the usual export of a modelled-in-place object) the
// vertex buffer is shared and the hits are bit for bit those of the instanced BVH. The rule
// depends only on the current instances and meshes, so an edited scene is placed as a fresh
// scene built from the edited description would be (bit-for-bit parity of viewport edits).
bool EmbreeScene::flattened(uint32_t instance) const {
  const uint32_t mesh = instance_mesh_[instance];
  return mesh < meshes_.size() && meshes_[mesh] != nullptr && users_[mesh] == 1 && instance_motion_[instance].empty() &&
         !meshes_[mesh]->has_motion() && meshes_[mesh]->num_triangles() > 0;
}

void EmbreeScene::detach(uint32_t instance) {
  RTCGeometry& geometry = instance_geometry_[instance];
  if (!geometry) return;
  rtcDetachGeometry(top_, instance);
  rtcReleaseGeometry(geometry);
  geometry = nullptr;
}

// Instances of a mesh without triangles (or with an unusable matrix: mesh kInvalid) are kept
// out of the top-level scene; the id stays reserved. A flattened instance's world-space
// triangles are rebuilt on every placement (a move or a new mesh re-flattens it).
void EmbreeScene::place(uint32_t instance) {
  const uint32_t mesh = instance_mesh_[instance];
  RTCGeometry& geometry = instance_geometry_[instance];
  if (flattened(instance)) {
    detach(instance);
    const TriangleMesh& triangles = *meshes_[mesh];
    const Transform& t = instance_transform_[instance];
    const float* vertices = triangles.embree_vertices();
    std::vector<float>& world = world_vertices_[instance];
    if (!is_identity(t)) {
      // World-space copy (padded by one vertex: Embree reads 16 bytes at the last one).
      const size_t n = triangles.arrays().num_vertices;
      world.assign(3 * n + 3, 0.0f);
      for (size_t v = 0; v < n; ++v) {
        const Vec3 p = t.point(Vec3(vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]));
        world[3 * v] = p.x;
        world[3 * v + 1] = p.y;
        world[3 * v + 2] = p.z;
      }
      vertices = world.data();
    } else {
      world.clear();
    }
    geometry = new_triangle_geometry(triangles, vertices);
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(top_, geometry, instance);  // geometry ID == instance id
    instance_flat_[instance] = 1;
    instance_quads_[instance] = nullptr;
    return;
  }
  if (instance_flat_[instance]) {
    detach(instance);
    instance_flat_[instance] = 0;
  }
  if (mesh < prototypes_.size() && prototypes_[mesh] == nullptr && meshes_[mesh] && meshes_[mesh]->num_triangles() > 0) {
    prototypes_[mesh] = build_prototype(*meshes_[mesh], quad_indices_[mesh], quad_pairs_[mesh]);
  }
  const bool usable = mesh < prototypes_.size() && prototypes_[mesh] != nullptr;
  instance_quads_[instance] = usable && !quad_pairs_[mesh].empty() ? &quad_pairs_[mesh] : nullptr;
  if (!usable) {
    detach(instance);
    return;
  }
  const bool attached = geometry != nullptr;
  if (!attached) geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(geometry, prototypes_[mesh]);
  const MotionTransform& keys_of = instance_motion_[instance];
  if (!keys_of.empty()) {
    // Object motion: M = T R S per key, R slerped and T, S interpolated linearly between keys
    // (geometry/motion.h computes the same transform for shading).
    const auto& keys = keys_of.keys();
    rtcSetGeometryTimeStepCount(geometry, unsigned(keys.size()));
    for (size_t k = 0; k < keys.size(); ++k) {
      const DecomposedTransform& d = keys[k];
      RTCQuaternionDecomposition q;
      rtcInitQuaternionDecomposition(&q);
      rtcQuaternionDecompositionSetQuaternion(&q, d.rotation.w, d.rotation.x, d.rotation.y, d.rotation.z);
      rtcQuaternionDecompositionSetScale(&q, d.sxx, d.syy, d.szz);
      rtcQuaternionDecompositionSetSkew(&q, d.sxy, d.sxz, d.syz);
      rtcQuaternionDecompositionSetTranslation(&q, d.translation.x, d.translation.y, d.translation.z);
      rtcSetGeometryTransformQuaternion(geometry, unsigned(k), &q);
    }
  } else {
    rtcSetGeometryTimeStepCount(geometry, 1);  // an edit may have taken the motion away
    float xfm[12];  // 3x4 row-major: the first three rows of the Blender matrix
    const Transform& t = instance_transform_[instance];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) xfm[4 * r + c] = t.m[r][c];
    rtcSetGeometryTransform(geometry, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, xfm);
  }
  rtcCommitGeometry(geometry);
  if (!attached) rtcAttachGeometryByID(top_, geometry, instance);  // geometry ID == instance id
}

// Re-places the other instances of `mesh` whose placement a change of its user count or
// triangles changes (a second user turns a flattened object into an instance, and back).
void EmbreeScene::replace_users(uint32_t mesh, uint32_t except) {
  if (mesh >= meshes_.size()) return;
  for (uint32_t i = 0; i < instance_mesh_.size(); ++i) {
    if (i == except || instance_mesh_[i] != mesh) continue;
    const bool flat = instance_geometry_[i] != nullptr && instance_flat_[i];
    if (flattened(i) != flat || instance_geometry_[i] == nullptr) place(i);
  }
}

void EmbreeScene::set_mesh(uint32_t mesh, const TriangleMesh* triangles) {
  if (mesh >= prototypes_.size()) {
    meshes_.resize(mesh + 1, nullptr);
    users_.resize(mesh + 1, 0);
    prototypes_.resize(mesh + 1, nullptr);
    quad_indices_.resize(mesh + 1);
    quad_pairs_.resize(mesh + 1);  // may move the per-mesh vectors: re-point every instance below
  }
  meshes_[mesh] = triangles;
  // The old BVH and its quad arrays stay alive until every instance points elsewhere; the new
  // one is built by the first instanced user placed (here or when an instance is added); a
  // flattened user re-flattens.
  std::vector<uint32_t> old_quads;
  std::vector<QuadPair> old_pairs;
  std::swap(quad_indices_[mesh], old_quads);  // a moved vector keeps its buffer, which Embree shares
  std::swap(quad_pairs_[mesh], old_pairs);
  RTCScene old = prototypes_[mesh];
  prototypes_[mesh] = nullptr;
  for (uint32_t i = 0; i < instance_mesh_.size(); ++i) {
    const uint32_t m = instance_mesh_[i];
    if (m == mesh) {
      place(i);
    } else if (m < quad_pairs_.size() && !instance_flat_[i]) {
      instance_quads_[i] = quad_pairs_[m].empty() ? nullptr : &quad_pairs_[m];
    }
  }
  if (old) rtcReleaseScene(old);
  check("replacing a mesh BVH");
}

void EmbreeScene::set_instance(uint32_t instance, uint32_t mesh, const Transform& world_from_object,
                               const MotionTransform* motion) {
  const uint32_t old = instance < instance_mesh_.size() ? instance_mesh_[instance] : Hit::kInvalid;
  store_instance(instance, world_from_object, motion);
  if (old < users_.size()) --users_[old];
  if (mesh < users_.size()) ++users_[mesh];
  instance_mesh_[instance] = mesh;
  place(instance);
  if (old != mesh) {
    replace_users(old, instance);
    replace_users(mesh, instance);
  }
  check("updating an instance");
}

void EmbreeScene::remove_instance(uint32_t instance) {
  if (instance < instance_geometry_.size()) set_instance(instance, Hit::kInvalid, Transform{}, nullptr);
}

void EmbreeScene::commit() {
  rtcCommitScene(top_);
  ++top_commits_;
  check("building the instance BVH");
}

void EmbreeScene::check(const char* what) const {
  if (rtcGetDeviceError(device_) != RTC_ERROR_NONE || !last_error_.empty()) {
    throw InputError(std::string("Embree failed while ") + what + ": " + last_error_);
  }
}

bool EmbreeScene::intersect(const Ray& ray, Hit& hit) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  fill_ray(ray, rh);
  rtcIntersect1(top_, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
    hit.instance = Hit::kInvalid;
    return false;
  }
  hit.t = rh.ray.tfar;
  hit.instance = instance_of(rh.hit.instID[0], rh.hit.geomID);
  hit.triangle = rh.hit.primID;
  hit.u = rh.hit.u;
  hit.v = rh.hit.v;
  to_triangle_hit(hit);
  return true;
}

bool EmbreeScene::occluded(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r;
  fill_ray(ray, r);
  rtcOccluded1(top_, &context, &r);
  return r.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

void EmbreeScene::intersect8(const RayPacket8& rays, const bool* active, Hit* hits) const {
  alignas(32) int valid[8];
  alignas(32) RTCRayHit8 rh;
  // The packet's rows are Embree's rows: copied whole (Embree writes tfar, the packet keeps its rays).
  std::memcpy(rh.ray.org_x, rays.org_x, sizeof(rh.ray.org_x));
  std::memcpy(rh.ray.org_y, rays.org_y, sizeof(rh.ray.org_y));
  std::memcpy(rh.ray.org_z, rays.org_z, sizeof(rh.ray.org_z));
  std::memcpy(rh.ray.dir_x, rays.dir_x, sizeof(rh.ray.dir_x));
  std::memcpy(rh.ray.dir_y, rays.dir_y, sizeof(rh.ray.dir_y));
  std::memcpy(rh.ray.dir_z, rays.dir_z, sizeof(rh.ray.dir_z));
  std::memcpy(rh.ray.tnear, rays.t_min, sizeof(rh.ray.tnear));
  std::memcpy(rh.ray.tfar, rays.t_max, sizeof(rh.ray.tfar));
  std::memcpy(rh.ray.time, rays.time, sizeof(rh.ray.time));
  for (int i = 0; i < 8; ++i) {
    valid[i] = active[i] ? -1 : 0;
    rh.ray.mask[i] = 0xffffffffu;
    rh.ray.id[i] = unsigned(i);
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect8(valid, top_, &context, &rh);
  for (int i = 0; i < 8; ++i) {
    if (!active[i] || rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
      hits[i].instance = Hit::kInvalid;
      continue;
    }
    hits[i].t = rh.ray.tfar[i];
    hits[i].instance = instance_of(rh.hit.instID[0][i], rh.hit.geomID[i]);
    hits[i].triangle = rh.hit.primID[i];
    hits[i].u = rh.hit.u[i];
    hits[i].v = rh.hit.v[i];
    to_triangle_hit(hits[i]);
  }
}

void EmbreeScene::bare_intersect1(const Ray* rays, size_t count) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  for (size_t i = 0; i < count; ++i) {
    RTCRayHit rh;
    fill_ray(rays[i], rh);
    rtcIntersect1(top_, &context, &rh);
  }
}

void EmbreeScene::bare_intersect8(const Ray* rays, size_t count) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (size_t i = 0; i + 8 <= count; i += 8) {
    alignas(32) int valid[8];
    alignas(32) RTCRayHit8 rh;
    fill_packet(rays + i, nullptr, rh, valid);
    rtcIntersect8(valid, top_, &context, &rh);
  }
}

void EmbreeScene::bare_occluded1(const Ray* rays, size_t count) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  for (size_t i = 0; i < count; ++i) {
    RTCRay r;
    fill_ray(rays[i], r);
    rtcOccluded1(top_, &context, &r);
  }
}

}  // namespace morpho
