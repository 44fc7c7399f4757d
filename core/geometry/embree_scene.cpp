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
  e.time = 0.0f;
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
    rh.ray.time[i] = 0.0f;
    rh.ray.mask[i] = 0xffffffffu;
    rh.ray.id[i] = unsigned(i);
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
}

}  // namespace

EmbreeScene::EmbreeScene(const std::vector<const TriangleMesh*>& meshes, const std::vector<InstanceGeometry>& instances) {
  // No "threads=N" config: it would cap TBB for the whole process, Blender included.
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw InputError("Embree: could not create a device");
  rtcSetDeviceErrorFunction(device_, embree_error_callback, &last_error_);

  prototypes_.assign(meshes.size(), nullptr);
  for (size_t m = 0; m < meshes.size(); ++m) {
    if (meshes[m] && meshes[m]->num_triangles() > 0) prototypes_[m] = build_prototype(*meshes[m]);
  }
  top_ = rtcNewScene(device_);
  for (size_t i = 0; i < instances.size(); ++i) attach_instance(uint32_t(i), instances[i].mesh, instances[i].world_from_object);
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

RTCScene EmbreeScene::build_prototype(const TriangleMesh& mesh) {
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, mesh.embree_vertices(), 0,
                             3 * sizeof(float), mesh.arrays().num_vertices);
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.arrays().triangles, 0,
                             3 * sizeof(uint32_t), mesh.num_triangles());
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
void EmbreeScene::attach_instance(uint32_t instance, uint32_t mesh, const Transform& world_from_object) {
  if (instance >= instance_geometry_.size()) {
    instance_geometry_.resize(instance + 1, nullptr);
    instance_mesh_.resize(instance + 1, Hit::kInvalid);
    instance_transform_.resize(instance + 1);
  }
  instance_mesh_[instance] = mesh;
  instance_transform_[instance] = world_from_object;
  RTCGeometry& geometry = instance_geometry_[instance];
  const bool usable = mesh < prototypes_.size() && prototypes_[mesh] != nullptr;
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
  float xfm[12];  // 3x4 row-major: the first three rows of the Blender matrix
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) xfm[4 * r + c] = world_from_object.m[r][c];
  rtcSetGeometryTransform(geometry, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, xfm);
  rtcCommitGeometry(geometry);
  if (!attached) rtcAttachGeometryByID(top_, geometry, instance);  // geometry ID == instance id
}

void EmbreeScene::set_mesh(uint32_t mesh, const TriangleMesh* triangles) {
  if (mesh >= prototypes_.size()) prototypes_.resize(mesh + 1, nullptr);
  RTCScene old = prototypes_[mesh];
  prototypes_[mesh] = triangles && triangles->num_triangles() > 0 ? build_prototype(*triangles) : nullptr;
  // Point the instances of this mesh at the new BVH (or take them out), keeping their transforms.
  for (uint32_t i = 0; i < instance_mesh_.size(); ++i) {
    if (instance_mesh_[i] == mesh) attach_instance(i, mesh, instance_transform_[i]);
  }
  if (old) rtcReleaseScene(old);
  check("replacing a mesh BVH");
}

void EmbreeScene::set_instance(uint32_t instance, uint32_t mesh, const Transform& world_from_object) {
  attach_instance(instance, mesh, world_from_object);
  check("updating an instance");
}

void EmbreeScene::remove_instance(uint32_t instance) {
  if (instance < instance_geometry_.size()) attach_instance(instance, Hit::kInvalid, Transform{});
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
