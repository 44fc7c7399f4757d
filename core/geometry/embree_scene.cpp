#include "geometry/embree_scene.h"

#include "base/error.h"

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

  prototypes_.assign(meshes.size(), nullptr);
  quad_indices_.resize(meshes.size());
  quad_pairs_.resize(meshes.size());
  for (size_t m = 0; m < meshes.size(); ++m) {
    if (meshes[m] && meshes[m]->num_triangles() > 0) prototypes_[m] = build_prototype(*meshes[m], quad_indices_[m], quad_pairs_[m]);
  }
  top_ = rtcNewScene(device_);
  for (size_t i = 0; i < instances.size(); ++i) {
    attach_instance(uint32_t(i), instances[i].mesh, instances[i].world_from_object, instances[i].motion);
  }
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
    geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, mesh.embree_vertices(), 0,
                               3 * sizeof(float), mesh.arrays().num_vertices);
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.arrays().triangles, 0,
                               3 * sizeof(uint32_t), mesh.num_triangles());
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

// Instances of a mesh without triangles (or with an unusable matrix: mesh kInvalid) are kept
// out of the top-level scene; the id stays reserved.
void EmbreeScene::attach_instance(uint32_t instance, uint32_t mesh, const Transform& world_from_object,
                                  const MotionTransform* motion) {
  if (instance >= instance_geometry_.size()) {
    instance_geometry_.resize(instance + 1, nullptr);
    instance_mesh_.resize(instance + 1, Hit::kInvalid);
    instance_transform_.resize(instance + 1);
    instance_motion_.resize(instance + 1);
    instance_quads_.resize(instance + 1, nullptr);
  }
  instance_mesh_[instance] = mesh;
  instance_transform_[instance] = world_from_object;
  if (motion != &instance_motion_[instance]) instance_motion_[instance] = motion ? *motion : MotionTransform{};
  RTCGeometry& geometry = instance_geometry_[instance];
  const bool usable = mesh < prototypes_.size() && prototypes_[mesh] != nullptr;
  instance_quads_[instance] = usable && !quad_pairs_[mesh].empty() ? &quad_pairs_[mesh] : nullptr;
  if (!usable) {
    if (geometry) {
      rtcDetachGeometry(top_, instance);
      rtcReleaseGeometry(geometry);
      geometry = nullptr;
    }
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
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) xfm[4 * r + c] = world_from_object.m[r][c];
    rtcSetGeometryTransform(geometry, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, xfm);
  }
  rtcCommitGeometry(geometry);
  if (!attached) rtcAttachGeometryByID(top_, geometry, instance);  // geometry ID == instance id
}

void EmbreeScene::set_mesh(uint32_t mesh, const TriangleMesh* triangles) {
  if (mesh >= prototypes_.size()) {
    prototypes_.resize(mesh + 1, nullptr);
    quad_indices_.resize(mesh + 1);
    quad_pairs_.resize(mesh + 1);  // may move the per-mesh vectors: re-point every instance below
  }
  // The new BVH is built over new quad arrays; the old ones stay alive until the old BVH is gone.
  std::vector<uint32_t> quads;
  std::vector<QuadPair> pairs;
  RTCScene old = prototypes_[mesh];
  prototypes_[mesh] = triangles && triangles->num_triangles() > 0 ? build_prototype(*triangles, quads, pairs) : nullptr;
  std::swap(quad_indices_[mesh], quads);  // a moved vector keeps its buffer, which Embree shares
  std::swap(quad_pairs_[mesh], pairs);
  // Point the instances of this mesh at the new BVH (or take them out), keeping their transforms.
  for (uint32_t i = 0; i < instance_mesh_.size(); ++i) {
    const uint32_t m = instance_mesh_[i];
    if (m == mesh) attach_instance(i, mesh, instance_transform_[i], &instance_motion_[i]);
    else if (m < quad_pairs_.size()) instance_quads_[i] = quad_pairs_[m].empty() ? nullptr : &quad_pairs_[m];
  }
  if (old) rtcReleaseScene(old);
  check("replacing a mesh BVH");
}

void EmbreeScene::set_instance(uint32_t instance, uint32_t mesh, const Transform& world_from_object,
                               const MotionTransform* motion) {
  attach_instance(instance, mesh, world_from_object, motion);
  check("updating an instance");
}

void EmbreeScene::remove_instance(uint32_t instance) {
  if (instance < instance_geometry_.size()) attach_instance(instance, Hit::kInvalid, Transform{}, nullptr);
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
  hit.instance = rh.hit.instID[0];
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

void EmbreeScene::intersect8(const Ray* rays, const bool* active, Hit* hits) const {
  alignas(32) int valid[8];
  alignas(32) RTCRayHit8 rh;
  fill_packet(rays, active, rh, valid);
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
    hits[i].instance = rh.hit.instID[0][i];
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
