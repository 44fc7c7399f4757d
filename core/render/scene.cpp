// Scene preparation and queries: the Embree scene built from the instances, the materials
// specialised for the render mode, motion, bounds and warnings. The edits that fill and change
// a scene are in scene_edit.cpp.
#include "render/scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "base/error.h"
#include "base/limits.h"
#include "color/colorimetry.h"
#include "render/lights/lamp.h"
#include "render/render_mode.h"
#include "shading/hit_context.h"
#include "shading/images.h"
#include "shading/material_inputs.h"

namespace morpho {
namespace {

bool transform_is_finite(const Transform& t) {
  for (auto& row : t.m)
    for (float v : row)
      if (!(std::abs(v) <= limits::kMaxCoordinate)) return false;
  return true;
}

// The upper 3x3 block's determinant, expanded along the first row: m[0][j] times cofactor j.
float determinant3(const Transform& t) {
  const auto& m = t.m;
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) + m[0][1] * (m[1][2] * m[2][0] - m[1][0] * m[2][2]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

// Inverse transpose of the upper 3x3 block; false when singular.
bool normal_matrix_of(const Transform& t, float out[3][3]) {
  const auto& m = t.m;
  const float c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
  const float c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
  const float c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
  const float det = determinant3(t);  // m[0][0] c00 + m[0][1] c01 + m[0][2] c02
  if (!(std::abs(det) > limits::kMinInstanceDeterminant)) return false;
  const float inv = 1.0f / det;
  // (M^-1)^T = cofactor(M) / det
  out[0][0] = c00 * inv;
  out[0][1] = c01 * inv;
  out[0][2] = c02 * inv;
  out[1][0] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * inv;
  out[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * inv;
  out[1][2] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * inv;
  out[2][0] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * inv;
  out[2][1] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * inv;
  out[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * inv;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(out[r][c])) return false;
  return true;
}


// The rotation taking unit vector a to unit vector b about their common normal (Rodrigues).
void rotation_between(Vec3 a, Vec3 b, float r[3][3]) {
  const Vec3 v = cross(a, b);
  const float c = dot(a, b);
  if (c < -0.999999f) {  // opposite: half a turn about any axis perpendicular to a
    const Frame f = Frame::from_normal(a);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r[i][j] = 2.0f * f.s[i] * f.s[j] - (i == j ? 1.0f : 0.0f);
    return;
  }
  const float k = 1.0f / (1.0f + c);
  const float vx[3][3] = {{0.0f, -v.z, v.y}, {v.z, 0.0f, -v.x}, {-v.y, v.x, 0.0f}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      float vx2 = 0.0f;
      for (int l = 0; l < 3; ++l) vx2 += vx[i][l] * vx[l][j];
      r[i][j] = (i == j ? 1.0f : 0.0f) + vx[i][j] + vx2 * k;
    }
}


// The inverse of an affine transform whose normal matrix (inverse transpose) is known.
Transform inverse_from_normal_matrix(const Transform& t, const float n[3][3]) {
  Transform inv;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) inv.m[r][c] = n[c][r];
  }
  const Vec3 shift = inv.vector(t.translation());
  inv.m[0][3] = -shift.x;
  inv.m[1][3] = -shift.y;
  inv.m[2][3] = -shift.z;
  return inv;
}

}  // namespace

TriangleAtTime PreparedInstance::moving_triangle_at(uint32_t triangle, float time) const {
  Vec3 r0, r1, r2;
  TriangleAtTime tri = rest_triangle(triangle, r0, r1, r2);
  Transform xf = world_from_object;
  if (!motion.empty()) {
    xf = motion.at(time);
    float nm[3][3];
    if (normal_matrix_of(xf, nm)) std::copy(&nm[0][0], &nm[0][0] + 9, &tri.normal_matrix[0][0]);
  }
  Vec3 q0 = r0, q1 = r1, q2 = r2;
  if (mesh->has_motion()) {
    mesh->triangle_vertices_at(triangle, time, q0, q1, q2);
    const Vec3 n_rest = cross(r1 - r0, r2 - r0), n_now = cross(q1 - q0, q2 - q0);
    if (dot(n_rest, n_rest) > 0.0f && dot(n_now, n_now) > 0.0f) {
      float turn[3][3], combined[3][3];
      rotation_between(normalize(n_rest), normalize(n_now), turn);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          combined[i][j] = tri.normal_matrix[i][0] * turn[0][j] + tri.normal_matrix[i][1] * turn[1][j] +
                           tri.normal_matrix[i][2] * turn[2][j];
      std::copy(&combined[0][0], &combined[0][0] + 9, &tri.normal_matrix[0][0]);
    }
  }
  tri.p0 = xf.point(q0);
  tri.p1 = xf.point(q1);
  tri.p2 = xf.point(q2);
  return tri;
}

Scene::Scene() : default_material_(default_material()) {}
Scene::~Scene() = default;

Scene::RenderScope::RenderScope(Scene& scene, const char* what) : scene_(scene) {
  const std::lock_guard<std::mutex> lock(scene.mutex_);
  if (scene.rendering_) {
    throw BusyError(std::string(what) + ": the scene is already rendering (render() or benchmark_rays() on another "
                    "thread, or called from a progress callback); one render at a time per Scene");
  }
  scene.rendering_ = true;
}

Scene::RenderScope::~RenderScope() {
  const std::lock_guard<std::mutex> lock(scene_.mutex_);
  scene_.rendering_ = false;
}

bool Scene::rendering() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return rendering_;
}

std::unique_lock<std::mutex> Scene::edit(const char* what) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (rendering_) {
    throw BusyError(std::string(what) + ": the scene is rendering (on another thread, or this is its progress or cancel "
                    "callback); edit it after render() returns, or between a render session's begin_edit() and "
                    "end_edit()");
  }
  return lock;
}

const TriangleMesh& Scene::live_mesh(uint32_t mesh, const char* what) const {
  if (mesh >= meshes_.size() || !meshes_[mesh]) {
    throw InputError(std::string(what) + ": mesh id " + std::to_string(mesh) + " does not exist (" +
                     std::to_string(num_meshes()) + " meshes)");
  }
  return *meshes_[mesh];
}

size_t Scene::num_meshes() const {
  return size_t(std::count_if(meshes_.begin(), meshes_.end(), [](const auto& m) { return m != nullptr; }));
}

size_t Scene::num_instances() const { return size_t(std::count(instance_live_.begin(), instance_live_.end(), char(1))); }

PreparedInstance Scene::prepared_instance(const InstanceDesc& desc) const {
  PreparedInstance inst;
  inst.mesh = meshes_[desc.mesh].get();
  inst.world_from_object = desc.world_from_object;
  inst.motion = usable_motion(desc, nullptr);  // a singular key: static (warnings() says so)
  inst.object_id = desc.object_id;
  inst.terminator_offset = clamp(desc.terminator_offset, 0.0f, 1.0f);
  // Instances with a non-finite or singular matrix (Blender's scale 0), or placed beyond the
  // coordinate limit, cannot be traced or shaded; they are left out and reported by warnings().
  const bool usable = instance_problem(desc, inst.normal_matrix).empty();
  if (!usable) inst.mesh = nullptr;
  else inst.object_from_world = inverse_from_normal_matrix(desc.world_from_object, inst.normal_matrix);
  inst.mirrored = usable && determinant3(desc.world_from_object) < 0.0f;
  for (int32_t id : desc.materials) inst.slot_materials.push_back(id >= 0 ? materials_[id].get() : &default_material_);
  if (inst.slot_materials.empty()) inst.slot_materials.push_back(&default_material_);
  return inst;
}

Rgb Scene::world_radiance() const {
  if (world_mean_) return *world_mean_;
  return world_spectrum_ ? rgb_from_emission(*world_spectrum_) : world_.color * world_.strength;
}

Images& Scene::images() {
  if (!images_) images_ = std::make_unique<Images>();
  return *images_;
}

int32_t Scene::attribute_id(const std::string& name) {
  for (size_t i = 0; i < attribute_names_.size(); ++i) {
    if (attribute_names_[i] == name) return int32_t(i);
  }
  invalidate();
  attribute_names_.push_back(name);
  return int32_t(attribute_names_.size() - 1);
}

const DenseSpectrum* Scene::world_spectrum() const { return world_spectrum_ ? &*world_spectrum_ : nullptr; }

bool Scene::has_spectral_elements() const {
  for (const auto& m : materials_) {
    if (m->has_spectral || m->emission_spectral.spectral()) return true;
  }
  return false;
}

void Scene::prepare_shading(const RenderSettings& settings) {
  if (!prepared()) prepare();
  effective_spectra_ = spectra_;
  effective_materials_.clear();
  effective_materials_.reserve(materials_.size());
  for (const auto& m : materials_) effective_materials_.push_back(material_for_mode(*m, settings, effective_spectra_));
  effective_default_ = material_for_mode(default_material_, settings, effective_spectra_);
  for (size_t i = 0; i < effective_materials_.size(); ++i) effective_materials_[i].id = int(i);
  effective_default_.id = int(effective_materials_.size());
  // This render's elements (the mode's rewrites): per-hit copies of the last render's are stale.
  for (Material& m : effective_materials_) m.shading_stamp = new_shading_stamp();
  for (size_t i = 0; i < instance_descs_.size(); ++i) {
    PreparedInstance& inst = prepared_instances_[i];
    inst.slot_materials.clear();
    for (int32_t id : instance_descs_[i].materials) {
      inst.slot_materials.push_back(id >= 0 ? &effective_materials_[size_t(id)] : &effective_default_);
    }
    if (inst.slot_materials.empty()) inst.slot_materials.push_back(&effective_default_);
  }
  shading_mode_ = settings.mode;
  if (images_) images_->set_max_memory_mb(settings.texture_memory_mb);
}

std::vector<const Material*> Scene::shading_materials() const {
  std::vector<const Material*> out;
  for (const Material& m : effective_materials_) out.push_back(&m);
  out.push_back(&effective_default_);
  return out;
}

// Whether camera samples carry a time: the camera or a usable instance moves over the shutter
// (prepare() and every edit that can change it, so an edited scene samples as a fresh one).
void Scene::update_motion() {
  has_motion_ = camera_desc_ && camera_desc_->motion.size() >= 2;
  for (size_t i = 0; i < prepared_instances_.size() && !has_motion_; ++i) {
    const PreparedInstance& inst = prepared_instances_[i];
    has_motion_ = instance_live(i) && inst.mesh && inst.moves();
  }
  if (camera_) camera_->set_time_sampled(has_motion_);
}

size_t Scene::num_triangles() const {
  size_t n = 0;
  for (const PreparedInstance& inst : prepared_instances_)
    if (inst.mesh) n += inst.mesh->num_triangles();  // skipped instances have no mesh
  return n;
}

void Scene::check_meshes() const {
  for (const auto& mesh : meshes_)
    if (mesh) mesh->check_indices();  // null: removed
}

std::string Scene::instance_problem(const InstanceDesc& desc, float normal_matrix[3][3]) const {
  return placement_problem(desc.mesh, desc.world_from_object, normal_matrix);
}

std::string Scene::placement_problem(uint32_t mesh, const Transform& world_from_object, float normal_matrix[3][3]) const {
  if (!transform_is_finite(world_from_object)) return "has a non-finite matrix (NaN, Inf or beyond +-1e12)";
  if (!normal_matrix_of(world_from_object, normal_matrix)) return "has a zero-scale (singular) matrix";
  // Embree transforms every ray into the instance: its world bounds must stay within range.
  const MeshValidation& v = meshes_[mesh]->validation();
  if (!v.has_bounds) return "";
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p((corner & 1) ? v.bounds_max.x : v.bounds_min.x, (corner & 2) ? v.bounds_max.y : v.bounds_min.y,
                 (corner & 4) ? v.bounds_max.z : v.bounds_min.z);
    const Vec3 w = world_from_object.point(p);
    if (!(std::abs(w.x) <= limits::kMaxCoordinate && std::abs(w.y) <= limits::kMaxCoordinate &&
          std::abs(w.z) <= limits::kMaxCoordinate)) {
      return "is placed or scaled beyond +-1e12";
    }
  }
  return "";
}

MotionTransform Scene::usable_motion(const InstanceDesc& desc, std::string* problem) const {
  if (desc.motion.empty()) return {};
  const std::string who = desc.name.empty() ? "instance" : "object '" + desc.name + "'";
  for (size_t k = 0; k < desc.motion.size(); ++k) {
    float nm[3][3];
    const std::string p = placement_problem(desc.mesh, desc.motion[k], nm);
    if (!p.empty()) {
      if (problem) *problem = who + ": motion key " + std::to_string(k) + " " + p;
      return {};
    }
  }
  try {
    return MotionTransform(desc.motion, who);
  } catch (const InputError& e) {
    if (problem) *problem = e.what();
    return {};
  }
}

// World bounds from each usable instance's transformed vertices (the sun's and the world's
// power estimates for light selection need the scene's size). Recomputed after every geometry
// edit, so that a moved or replaced mesh changes the light sampler as a full rebuild would.
void Scene::update_bounds() {
  bool any = false;
  Vec3 lo(1e30f), hi(-1e30f);
  for (const PreparedInstance& inst : prepared_instances_) {
    if (!inst.mesh) continue;
    const MeshArrays& a = inst.mesh->arrays();
    for (uint32_t i = 0; i < a.num_vertices; ++i) {
      const Vec3 p = inst.world_from_object.point(inst.mesh->vertex(i));
      if (!is_finite(p)) continue;
      lo = min(lo, p);
      hi = max(hi, p);
      any = true;
    }
  }
  bounds_min_ = any ? lo : Vec3(-1.0f);
  bounds_max_ = any ? hi : Vec3(1.0f);
}

void Scene::prepare() {
  if (!camera_desc_) throw InputError("the scene has no camera");
  camera_ = std::make_unique<Camera>(*camera_desc_);

  prepared_instances_.clear();
  std::vector<InstanceGeometry> geometry;
  for (size_t i = 0; i < instance_descs_.size(); ++i) {
    if (!instance_live_[i]) {
      prepared_instances_.emplace_back();
      prepared_instances_.back().slot_materials.push_back(&default_material_);
      geometry.push_back({Hit::kInvalid, Transform{}, nullptr});
      continue;
    }
    const InstanceDesc& desc = instance_descs_[i];
    prepared_instances_.push_back(prepared_instance(desc));
    geometry.push_back({prepared_instances_.back().mesh ? desc.mesh : Hit::kInvalid, desc.world_from_object, nullptr});
  }
  for (size_t i = 0; i < geometry.size(); ++i) {
    if (!prepared_instances_[i].motion.empty()) geometry[i].motion = &prepared_instances_[i].motion;
  }
  update_motion();
  effective_spectra_ = spectra_;
  std::vector<const TriangleMesh*> meshes;
  for (const auto& m : meshes_) meshes.push_back(m.get());

  update_bounds();

  const auto start = std::chrono::steady_clock::now();
  embree_ = std::make_unique<EmbreeScene>(meshes, geometry);
  top_level_dirty_ = false;
  bvh_build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const auto& m : meshes_) m->bind_attribute_ids(attribute_names_);
  world_mean_.reset();
  if (world_.program) world_mean_ = world_program_mean();
}

// The mean radiance of a world program over the sphere (area-weighted latitude-longitude grid):
// its RGB form where one value stands for the world (lighting switch, spectral form, warnings).
Rgb Scene::world_program_mean() const {
  constexpr int kRows = 32, kColumns = 64;
  Rgb sum;
  float weight = 0.0f;
  ShadingScratch& scratch = shading_scratch(0);
  for (int r = 0; r < kRows; ++r) {
    const float theta = kPi * (float(r) + 0.5f) / float(kRows);
    const float w = std::sin(theta);
    for (int c = 0; c < kColumns; ++c) {
      const float phi = kTwoPi * (float(c) + 0.5f) / float(kColumns);
      Ray ray;
      ray.origin = camera_->position();
      ray.direction = Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      const ShaderGlobals ctx = shader_globals_for_world(*this, ray, false);
      sum += evaluate_world_program(*world_.program, world_.radiance_slot, ctx, scratch) * w;
      weight += w;
    }
  }
  return sum / weight;
}

void Scene::ensure_prepared() {
  if (!embree_) {
    prepare();
    return;
  }
  if (!camera_) camera_ = std::make_unique<Camera>(*camera_desc_);
  if (top_level_dirty_) {
    embree_->commit();
    update_bounds();
    top_level_dirty_ = false;
  }
  update_motion();  // instance edits (motion keys, a deforming replacement mesh) change it
  // A world program's mean (world_radiance) after set_world or set_camera (its rays start there).
  if (world_.program && !world_mean_) world_mean_ = world_program_mean();
}

std::vector<std::string> Scene::warnings() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  for (const auto& mesh : meshes_) {
    if (!mesh) continue;
    const MeshValidation& v = mesh->validation();
    if (v.degenerate_triangles)
      out.push_back("mesh '" + mesh->name() + "': " + std::to_string(v.degenerate_triangles) +
                    " degenerate (zero-area) triangles are skipped");
    if (v.nonfinite_triangles)
      out.push_back("mesh '" + mesh->name() + "': " + std::to_string(v.nonfinite_triangles) +
                    " triangles with NaN/Inf vertices are skipped");
    if (v.huge_triangles)
      out.push_back("mesh '" + mesh->name() + "': " + std::to_string(v.huge_triangles) +
                    " triangles with vertices beyond +-1e12 are skipped");
    if (v.nonfinite_normals)
      out.push_back("mesh '" + mesh->name() + "': " + std::to_string(v.nonfinite_normals) +
                    " triangles have NaN/Inf normals; their geometric normal is used");
  }
  for (size_t i = 0; i < instance_descs_.size(); ++i) {
    if (!instance_live_[i]) continue;
    const InstanceDesc& desc = instance_descs_[i];
    const std::string who = (desc.name.empty() ? "instance " + std::to_string(i) : "object '" + desc.name + "'") +
                            " (mesh '" + meshes_[desc.mesh]->name() + "')";
    float nm[3][3];
    const std::string problem = instance_problem(desc, nm);
    if (!problem.empty()) {
      out.push_back(who + " " + problem + " and is skipped");
      continue;
    }
    const uint32_t slots = uint32_t(std::max<size_t>(desc.materials.size(), 1));
    const uint32_t used = meshes_[desc.mesh]->validation().max_material_index;
    if (used >= slots) {
      out.push_back(who + ": triangles use material slot " + std::to_string(used) + " but the object has " +
                    std::to_string(slots) + " slot(s); they use the last slot, as in Blender");
    }
    std::string motion_problem;
    usable_motion(desc, &motion_problem);
    if (!motion_problem.empty()) out.push_back(motion_problem + "; it is rendered without motion blur");
  }
  for (size_t l = 0; l < lights_.size(); ++l) {
    if (lamp_power(lights_[l], 1.0f) > 0.0f) continue;
    const std::string& name = lights_[l].name();
    out.push_back("light " + std::to_string(l) + (name.empty() ? "" : " ('" + name + "')") +
                  " has zero area or power and is skipped");
  }
  bool emissive = false;
  for (const auto& m : materials_) emissive |= !m->emission_rgb.is_black() || m->emission_spectral.spectral();
  if (lights_.empty() && world_radiance().is_black() && !emissive) {
    out.push_back("the scene has no lights, no emissive materials and a black world: the image will be black");
  }
  if (!camera_desc_) out.push_back("the scene has no camera");
  if (images_) {
    for (std::string& w : images_->warnings()) out.push_back(std::move(w));
  }
  return out;
}

}  // namespace morpho
